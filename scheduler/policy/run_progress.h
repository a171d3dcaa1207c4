// RunProgress: the scheduler's bookkeeping of one run between its checkpoints — which episodes may
// be handed out now, which are out on a lease, what came back, and when a checkpoint can be
// committed with the rows it covers. Pure: no DDS, no SQLite; scheduler/app drives it.
//
// Work of a run (SPEC.md §3):
//   training episode e          in order; at most `train_window` out at once. The learner serves
//                               episode e only after e - 1 has ended there (max_policy_lag 0:
//                               episode e needs the weights after every transition of e - 1), so
//                               a window of 2 lets the worker of e + 1 reset its world and reach
//                               its first decision while e runs, and results stay exact;
//   curve point v (eval)        one deterministic episode per training context with the policy
//                               frozen after v training episodes; v = 0, eval_every, 2 eval_every..;
//   validation (eval at total)  one deterministic episode per validation context after the last.
// Evaluation episodes of a version are independent of each other and of later training, so they
// run in parallel on any workers; they are handed out before training episodes.
//
// Commits: the learner checkpoints after every checkpoint_every-th training episode and after the
// last. The checkpoint at k is committed once episodes [committed, k) have all come back and every
// curve point v <= k is complete, together with those rows, so a database never holds a checkpoint
// without the results it covers, nor results without their checkpoint. The run is finished when
// the checkpoint at `episodes` is committed and the validation evaluation is complete.
//
// Thread safety: none; the scheduler's loop owns it.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace btrl::scheduler {

enum class WorkKind { kTrain, kEvalCurve, kEvalValidation };

struct WorkItem {
  WorkKind kind = WorkKind::kTrain;
  int64_t episode = 0;  // kTrain: the training episode; evaluations: the version
  int context_index = 0;  // evaluations: the context; kTrain: filled by the caller's plan
  auto operator<=>(const WorkItem&) const = default;
};

struct TrainResult {
  int64_t episode = 0;
  int context_index = 0;
  double episode_return = 0;
  std::string outcome;
  int steps = 0;
  int transitions = 0;
  int64_t env_steps = 0;
  int64_t gradient_steps = 0;
  std::string worker;
  double wall_ms = 0;
};

struct EvalResult {
  int context_index = 0;
  double episode_return = 0;
  std::string outcome;
  int steps = 0;
};

struct CurveResult {
  int64_t episode = 0;
  double mean_return = 0;
  int collisions = 0;
  int successes = 0;
};

// A checkpoint as the learner sent it (opaque bytes here).
struct PendingCheckpoint {
  int64_t episodes_done = 0;
  std::string learner_state;
  int64_t replay_first_row = 0;
  int64_t replay_total_rows = 0;
  std::string replay_rows;
};

// What to write in one transaction.
struct Commit {
  PendingCheckpoint checkpoint;
  std::vector<TrainResult> episodes;   // [previous commit, checkpoint.episodes_done)
  std::vector<CurveResult> curve;      // points in (previous commit, episodes_done] (0 included first)
  std::vector<CurveResult> full_curve; // every point <= episodes_done, for the checkpoint state
};

struct RunShape {
  int64_t episodes = 0;
  int eval_every = 20;      // 0: no learning curve
  int num_training = 1;
  int num_validation = 20;
  int train_window = 1;     // training episodes out at once (1: the next is leased when one ends)
};

class RunProgress {
 public:
  // A run resuming after `committed` training episodes (0: fresh) whose committed curve is `curve`.
  RunProgress(const RunShape& shape, int64_t committed, std::vector<CurveResult> curve);

  const RunShape& shape() const { return shape_; }
  int64_t committed() const { return committed_; }
  int64_t train_done() const { return train_done_; }  // training episodes come back
  const std::vector<CurveResult>& curve() const { return curve_; }

  // Work that may start now and is not out: evaluations first (oldest version first), then the
  // training episodes of the window, in order. At most `max` items.
  std::vector<WorkItem> Ready(size_t max) const;
  // The first training episode of the window that is not out, if any.
  std::optional<WorkItem> NextTrain() const;
  void Leased(const WorkItem& w) { out_.insert(w); }
  // A lease was lost (worker gone, episode failed): the item is ready again.
  void Lost(const WorkItem& w) { out_.erase(w); }

  // Results; false (and nothing changes) for an item that is not out — a duplicate or stale one.
  // A training result ahead of an earlier one still out is held until the earlier one is back.
  bool CompleteTrain(const TrainResult& r);
  bool CompleteEval(const WorkItem& w, const EvalResult& r);
  // A checkpoint from the learner; false if it is not newer than the committed one.
  bool OfferCheckpoint(PendingCheckpoint c);
  // The next commit that is complete, if any (advances committed()).
  std::optional<Commit> TakeCommit();
  // Validation results, in context order, once complete.
  std::optional<std::vector<EvalResult>> Validation() const;
  bool Finished() const { return committed_ == shape_.episodes && Validation().has_value(); }

  // Training episodes come back but not committed yet (lost if the learner goes away).
  int64_t uncommitted() const { return train_done_ - committed_; }
  // Items out on a lease now.
  size_t out() const { return out_.size(); }

  // Forgets everything after the committed checkpoint: uncommitted training results, curve points
  // and validation results not covered by it, offered checkpoints and the items out. Afterwards the
  // run is in the state a RunProgress built from its last committed checkpoint starts in (what the
  // scheduler does when the run's learner goes away and the run moves to another one).
  void RewindToCommitted();

  // Bytes held by this object and its containers (an estimate from element and node sizes).
  size_t ApproxBytes() const;

 private:
  bool IsCurveVersion(int64_t v) const {
    return shape_.eval_every > 0 && v % shape_.eval_every == 0 && v <= shape_.episodes;
  }
  int ContextsOf(WorkKind k) const {
    return k == WorkKind::kEvalValidation ? shape_.num_validation : shape_.num_training;
  }

  RunShape shape_;
  int64_t committed_ = 0;
  int64_t train_done_ = 0;
  std::vector<CurveResult> curve_;               // complete points, in episode order
  size_t committed_curve_ = 0;                   // leading points of curve_ in the committed checkpoint
  std::vector<TrainResult> uncommitted_;         // training results after committed_
  std::map<int64_t, TrainResult> ahead_;         // back before an earlier episode of the window
  std::map<int64_t, std::map<int, EvalResult>> curve_partial_;  // version -> context -> result
  std::map<int, EvalResult> validation_;
  std::set<WorkItem> out_;
  std::map<int64_t, PendingCheckpoint> checkpoints_;  // offered, not yet committed
};

}  // namespace btrl::scheduler
