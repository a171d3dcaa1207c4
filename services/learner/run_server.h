// RunServer: one run as the learner service hosts it — central inference over the run's
// train::Learner (SEED RL's design; SAC's RunLearner or BT-BO's BoLearner, chosen by the method,
// services/train/learner.h): workers send the observation at each decision together with the transition
// completed just before it; the server inserts the transition (taking its gradient steps), then
// answers with the action. Requests are processed strictly in episode order, so an action is always
// chosen with the weights after every earlier transition's update — max_policy_lag 0, exactly the
// single-process loop (services/train/trainer.h) spread over processes. With max_policy_lag k > 0
// the server answers first and takes the owed gradient steps in Settle(), which the service calls
// right after sending the reply, while the worker simulates: the same fixed schedule as the
// in-process loop (services/train/run_learner.h), so lag k is as reproducible as lag 0.
//
// Transport-free: requests and replies are plain structs; services/learner/learner_service.h
// converts DDS messages to these and back.
//
// Exactly-once under retries: the served actions of the two newest training episodes are cached,
// so a worker re-running a lost episode from step 0 gets the same actions back (its observations
// are checked against the cache) and its transitions, already inserted, are counted as duplicates
// and stored once. Two, because the scheduler may lease episode e + 1 before e's summary is back
// (scheduler/policy/run_progress.h): e + 1 can start here while e's worker is lost on the way to
// the scheduler, and e is then re-run. Evaluation requests use a frozen policy per evaluation version
// (training episodes done when it was frozen; Learner::Freeze), kept for the last kKeptSnapshots
// versions. A BT-BO run answers its single decision per episode with the context's suggestion and
// learns when the end request brings the episode's transition; it publishes no network weights.
//
// A restarted episode: a hardware worker holds an episode's transitions back until it ends (an
// aborted episode on a robot must leave nothing in the replay) and re-runs an aborted one from
// step 0 with observations a robot never reproduces. A step-0 request for the open episode whose
// observation differs from the cached one, while none of its transitions has been accepted, starts
// the episode afresh (same exploration stream); anything else that differs is still refused.
//
// Thread safety: none; one slot thread drives a RunServer.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/rl/policy_snapshot.h"
#include "idl/checkpoint.pb.h"
#include "services/train/learner.h"
#include "services/train/run_learner.h"
#include "services/train/run_setup.h"
#include "services/train/trainer.h"
#include "workers/rollout/upper_level.h"

namespace btrl::learner {

enum class EpisodeMode { kTrain, kEvalCurve, kEvalValidation };

struct ActionRequest {
  uint64_t lease_id = 0;
  EpisodeMode mode = EpisodeMode::kTrain;
  int64_t episode = 0;       // kTrain: training episode index
  int64_t eval_version = 0;  // evaluations: the frozen policy's version
  int step = 0;              // decision index within the episode
  std::vector<float> obs;    // empty when `end`
  std::optional<rollout::Transition> transition;  // completed just before this request
  bool end = false;          // kTrain: the episode ended; `transition` is its last
};

enum class ReplyCode { kOk, kRejected, kRetry };

struct ActionReply {
  ReplyCode code = ReplyCode::kOk;
  std::string message;        // why, when not kOk
  std::vector<float> action;  // kOk and not `end`
  int64_t env_steps = 0;
  int64_t gradient_steps = 0;
};

// Counters of rejected input, by reason (also in LearnerStatus).
struct RejectCounters {
  uint64_t malformed = 0;  // sizes, non-finite values, a transition that does not match
  uint64_t stale = 0;      // an episode or version no longer served
  uint64_t future = 0;     // a version beyond the run's budget
  uint64_t duplicates = 0; // transitions delivered again (stored once)
  uint64_t inserted = 0;
};

// What a finished training episode asks the service to publish.
struct CheckpointOut {
  int64_t episodes_done = 0;
  std::string learner_state;     // serialised checkpoint::LearnerState
  int64_t replay_first_row = 0;  // replay rows [first, total) since the previous checkpoint
  int64_t replay_total_rows = 0;
  std::string replay_rows;
};

class RunServer {
 public:
  static constexpr int kKeptSnapshots = 16;

  // checkpoint_every: training episodes between checkpoints (the last episode always checkpoints).
  static StatusOr<std::unique_ptr<RunServer>> Create(const train::TrainOptions& options,
                                                     int checkpoint_every);

  // Restores a checkpoint taken after `episodes_done` training episodes. Only before any request.
  Status Restore(const checkpoint::LearnerState& state, std::string_view replay_rows,
                 int64_t episodes_done);

  // Handles one request. nullopt: the request must wait for training to progress (an evaluation of
  // a version not reached yet, or a training episode whose predecessor is still running); hand it
  // again after a later request was answered.
  std::optional<ActionReply> Handle(const ActionRequest& request);

  // Takes the gradient steps a lag > 0 defers past the reply just sent (a no-op at lag 0). A failed
  // step fails the run: every later request is rejected with the reason.
  void Settle();

  // Events of the last Handle (each taken once). Weights only for learners with a network (SAC).
  std::optional<CheckpointOut> TakeCheckpoint();
  std::optional<rl::PolicySnapshot> TakeWeights();

  const train::TrainOptions& options() const { return options_; }
  const train::RunSetup& setup() const { return setup_; }
  int64_t episodes_done() const { return episodes_done_; }
  int64_t env_steps() const { return learner_->env_steps(); }
  int64_t gradient_steps() const { return learner_->gradient_steps(); }
  const RejectCounters& counters() const { return counters_; }

 private:
  struct EpisodeCache {
    int64_t episode = -1;
    Rng rng;
    std::vector<std::vector<float>> obs, actions;  // per served step
    int inserted = 0;                               // transitions of it accepted (new or duplicate)
    bool ended = false;
    int64_t end_env_steps = 0, end_gradient_steps = 0;
  };

  RunServer() = default;
  bool IsEvalVersion(int64_t v) const;
  void Freeze(int64_t version);
  ActionReply Reject(uint64_t* counter, std::string message);
  std::optional<ActionReply> HandleTrain(const ActionRequest& r);
  std::optional<ActionReply> HandleEval(const ActionRequest& r);
  Status InsertChecked(EpisodeCache& ep, const rollout::Transition& t);
  void AfterEpisode();

  train::TrainOptions options_;
  int checkpoint_every_ = 100;
  train::RunSetup setup_;
  std::unique_ptr<train::Learner> learner_;
  int64_t episodes_done_ = 0;
  EpisodeCache current_;   // the newest training episode served
  EpisodeCache previous_;  // the one before it (ended)
  std::map<int64_t, std::unique_ptr<train::FrozenPolicy>> snapshots_;
  int64_t replay_checkpointed_ = 0;  // replay rows already sent with a checkpoint
  std::optional<CheckpointOut> checkpoint_;
  std::optional<rl::PolicySnapshot> weights_;
  RejectCounters counters_;
  Status failed_ = Status::Ok();  // a gradient step failed: the run cannot continue
};

}  // namespace btrl::learner
