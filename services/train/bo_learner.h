// BoLearner: the Learner of method bt-bo (SPEC.md §3 BT-BO) — one Bayesian optimiser
// (core/bo/bayesian_optimiser.h: GP Matérn 5/2 ARD, expected improvement, Latin-hypercube start)
// per training context, maximising the episode return of the tree run with parameters theta. The
// episodes are bt-sac-episode's (one decision per episode, obs = the observed context, one
// terminal transition whose reward is the whole return), so workers and the learner service
// serve it unchanged.
//
// Units: the optimisers work in action units, [-1, 1] per component of the tree's parameter space
// (named "1.dx", "1.dz", ...): exactly the action the episode-based actor rescales to each port's
// bounds (rollout::Unscale), so the point observed is the point the episode ran, bit for bit. The
// GP normalises inputs to the unit box, so this is the same optimisation as in task units.
//
// Which context: a training episode's context is the run plan's context index for it
// (RunPlan::ContextIndexForEpisode; bt-bo runs cycle, so context e mod n gets its (e div n)-th
// evaluation). Explore = that optimiser's Suggest(); Insert = Observe(action, episode return,
// unscaled). Greedy actions (learning curve, validation) only know the observation: they use the
// best action observed so far for the training context whose key observation is nearest in the
// observed-context space normalised by its bounds (each dimension divided by hi - lo; ties go to
// the lower index). A context's key is the observation of its first inserted transition (for
// obstacle2d the context itself, so a training context maps to itself and a validation context to
// the nearest training context). Before any context has a key, the greedy action is 0 (every
// parameter at the middle of its bounds).
//
// Randomness: context i's optimiser draws from Rng(seed).Derive({"bt-bo", i}) (seed: the run's
// SeedPlan::init), its suggestions a function of that stream and its observations alone; the
// episode stream passed to Explore is not used. The same seed and transitions give bit-identical
// suggestions, and Capture/Restore continue a run exactly (the optimisers replay their
// observations, hyper-parameter refits included, on the next Suggest()).
//
// Errors: a transition that is not its episode's single one (index != 0), of the wrong size, with
// a non-finite value or an action outside [-1, 1] is InvalidArgument and changes nothing; a
// duplicate (episode, index) is AlreadyExists; a failed GP fit fails Explore (Internal).
//
// Thread safety: none; one thread drives it.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/bo/bayesian_optimiser.h"
#include "core/rl/replay_table.h"
#include "core/tasks/context.h"
#include "services/train/learner.h"
#include "services/train/run_setup.h"
#include "workers/rollout/run_plan.h"

namespace btrl::train {

struct BoLearnerOptions {
  int obs_dim = 0;                       // the observed context's size
  std::vector<bo::BoDimension> dims;     // one per action component, bounds [-1, 1]
  bo::BoOptions bo;                      // initial_points; budget = evaluations per context
  rollout::RunPlan plan;                 // training contexts and each episode's context index
  tasks::ContextSpace observed_space;    // obs_dim bounded dimensions, for Greedy's matching
  uint64_t seed = 0;                     // parent of the per-context streams
  int64_t replay_capacity = 1000000;     // evaluations the table keeps (rows for the replay log)
};

// The options of a bt-bo run: the parameter space's components, the options' initial points and
// evaluations per context, the plan, the task's observed-context space and SeedPlan::init. The
// table's capacity is the options' buffer_size, the capacity the scheduler and RecordedRun record
// for every run's replay log.
StatusOr<BoLearnerOptions> BoLearnerOptionsFor(const TrainOptions& options, const RunSetup& setup);

// What a greedy BT-BO action needs: per training context its key observation and best action.
struct BoGreedyTable {
  std::vector<double> scale;               // 1 / (hi - lo) per observed dimension
  std::vector<std::vector<float>> keys;    // per context; empty: no transition yet
  std::vector<std::vector<float>> best;    // per context; empty with its key
  int action_dim = 0;

  // The keyed context nearest to obs (normalised), -1 when none has a key.
  int Nearest(std::span<const float> obs) const;
  // best[Nearest(obs)], or zeros when no context has a key. InvalidArgument on wrong sizes.
  Status Act(std::span<const float> obs, std::span<float> action) const;
};

class BoLearner final : public Learner {
 public:
  // Fails on bad dimensions or BO options, a plan without training contexts, or an observed space
  // whose size is not obs_dim.
  static StatusOr<std::unique_ptr<BoLearner>> Create(BoLearnerOptions options);

  int obs_dim() const override { return options_.obs_dim; }
  int action_dim() const override { return static_cast<int>(options_.dims.size()); }

  Status Explore(int64_t episode, Rng& episode_rng, std::span<const float> obs,
                 std::span<float> action) override;
  Status Greedy(std::span<const float> obs, std::span<float> action) override;
  Status Insert(int64_t episode, const rollout::Transition& t) override;
  Status Settle() override { return Status::Ok(); }

  StatusOr<std::unique_ptr<FrozenPolicy>> Freeze(int64_t version) override;
  std::optional<rl::PolicySnapshot> Weights(int64_t version) override { return std::nullopt; }

  int64_t env_steps() const override { return table_.limiter().inserts(); }
  int64_t gradient_steps() const override { return 0; }
  const rl::ReplayTable& table() const override { return table_; }

  checkpoint::LearnerState Capture() const override;
  std::string ReplayRows(int64_t from, int64_t to) const override;
  int64_t replay_row_bytes() const override { return table_.buffer().bytes_per_transition(); }
  Status Restore(const checkpoint::LearnerState& state, std::string_view replay_rows) override;

  int num_contexts() const { return static_cast<int>(optimisers_.size()); }
  const bo::BayesianOptimiser& optimiser(int context) const { return optimisers_.at(context); }
  const BoGreedyTable& greedy_table() const { return greedy_; }

 private:
  explicit BoLearner(BoLearnerOptions options);
  Rng ContextStream(int context) const;

  BoLearnerOptions options_;
  std::vector<bo::BayesianOptimiser> optimisers_;
  std::vector<double> best_y_;  // per context, with greedy_.best
  BoGreedyTable greedy_;
  rl::ReplayTable table_;
};

}  // namespace btrl::train
