// Trainer: one run — one (task, method, training-set size, seed) cell of a sweep — in one process:
// episodes in the task's simulated world, transitions into a replay buffer, one SAC gradient step
// per transition (SB3's train_freq = 1, gradient_steps = 1, taken between two actions of an
// episode as SB3 does between env steps), the learning curve on the training contexts and a final
// deterministic evaluation on the validation contexts (SPEC.md §2, §3).
//
// Methods:
//   bt-sac          the paper's step-based upper-level policy pi_up(c, i, x) -> theta_hat^i
//   bt-sac-episode  the episode-based baseline: pi(c) -> theta (all m components) once per episode
//   sac             flat SAC on motion (obstacle2d only, no BT)
//
// Randomness: every stream derives from the seed (see SeedPlan) and is part of the trainer's
// state, so the same options give byte-identical results and a checkpoint resumes exactly.
// Thread safety: none; one trainer per thread (call rl::ConfigureLearnerMath() first).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/random.h"
#include "core/common/status.h"
#include "core/tasks/context.h"
#include "core/tasks/outcome.h"
#include "services/train/learning_curve.h"
#include "workers/sim/task.h"

namespace btrl::rl {
class ReplayBuffer;
class SacLearner;
}  // namespace btrl::rl

namespace btrl::train {

enum class Method { kBtSac, kBtSacEpisode, kSac };
std::string_view MethodName(Method m);
StatusOr<Method> ParseMethod(std::string_view name);

// The validation contexts are the same for every run: a Latin hypercube from this fixed seed.
inline constexpr uint64_t kValidationSeed = 20250520;

struct TrainOptions {
  sim::TaskOptions task;      // task name, K, optional tree file
  Method method = Method::kBtSac;
  bool one_hot_index = false; // bt-sac: AN index i one-hot instead of a scalar (SPEC.md §2.1)
  int num_contexts = 20;      // training contexts, Latin hypercube
  int64_t seed = 0;           // every random stream of the run derives from it
  int episodes = 2000;        // training episodes
  int eval_every = 20;        // training episodes between learning-curve points (0: none)
  int num_validation = 20;    // validation contexts
  uint64_t validation_seed = kValidationSeed;
  // SAC, Stable-Baselines3 defaults (SPEC.md §3).
  double learning_rate = 3e-4;
  int batch_size = 256;
  int64_t buffer_size = 1000000;
  int learning_starts = 100;  // uniform random actions for the first transitions
  double tau = 0.005;
  double gamma = 0.99;
  int gradient_steps = 1;     // per transition
  std::vector<int64_t> hidden = {256, 256};
  double reward_scale = 0;    // 0: the task's default (obstacle2d: 0.01)

  // Names the first bad field.
  Status Validate() const;
};

// The seeds a run's streams come from, recorded with its results.
struct SeedPlan {
  uint64_t contexts;    // training-context Latin hypercube (shared by all methods of a seed)
  uint64_t init;        // network initialisation
  uint64_t episodes;    // which training context each episode uses
  uint64_t explore;     // random warm-up actions and the stochastic policy's noise
  uint64_t replay;      // minibatch sampling
  uint64_t update;      // the actor's reparameterisation noise in updates
};
SeedPlan DeriveSeeds(int64_t seed, int num_contexts);

struct EpisodeRecord {
  int episode = 0;            // 0-based training episode index
  int context_index = 0;      // into training_contexts()
  double episode_return = 0;  // unscaled
  tasks::Outcome outcome = tasks::Outcome::kRunning;
  int steps = 0;              // way-points
  int transitions = 0;        // transitions this episode added to the buffer
  int64_t env_steps = 0;      // transitions so far in the run
  int64_t gradient_steps = 0; // updates so far in the run
};

struct ContextResult {
  int index = 0;
  tasks::Context context;
  double episode_return = 0;
  tasks::Outcome outcome = tasks::Outcome::kRunning;
  int steps = 0;
};

struct Evaluation {
  std::vector<ContextResult> contexts;
  double mean_return = 0;
  int collisions = 0;
  int successes = 0;
};

class TrainerObserver {
 public:
  virtual ~TrainerObserver() = default;
  virtual void OnEpisode(const EpisodeRecord& e) {}
  virtual void OnCurvePoint(const CurvePoint& p) {}
};

class Trainer {
 public:
  static StatusOr<std::unique_ptr<Trainer>> Create(const TrainOptions& options);
  ~Trainer();

  const TrainOptions& options() const { return options_; }
  const sim::Task& task() const { return *task_; }
  const SeedPlan& seeds() const { return seeds_; }
  const std::vector<tasks::Context>& training_contexts() const { return train_contexts_; }
  const std::vector<tasks::Context>& validation_contexts() const { return validation_contexts_; }
  int obs_dim() const { return obs_dim_; }
  int action_dim() const { return action_dim_; }

  // One training episode; after every eval_every-th it evaluates a learning-curve point.
  Status TrainEpisode(TrainerObserver* observer);
  // TrainEpisode until options().episodes are done (the first curve point, at episode 0, included).
  Status TrainAll(TrainerObserver* observer);
  // Deterministic policy, one episode per context.
  StatusOr<Evaluation> Evaluate(const std::vector<tasks::Context>& contexts);

  int episodes_done() const { return episodes_done_; }
  int64_t env_steps() const { return env_steps_; }
  const std::vector<CurvePoint>& curve() const { return curve_; }

  // State for checkpoints (see storage/checkpoint).
  rl::SacLearner& learner() { return *learner_; }
  rl::ReplayBuffer& replay() { return *replay_; }
  Rng& episode_rng() { return episode_rng_; }
  Rng& explore_rng() { return explore_rng_; }
  Rng& replay_rng() { return replay_rng_; }
  Rng& update_rng() { return update_rng_; }
  void RestoreProgress(int episodes_done, int64_t env_steps, std::vector<CurvePoint> curve);

 private:
  class Impl;
  friend class Impl;
  Trainer() = default;

  // Adds one transition and takes the gradient steps due after it.
  Status AddTransition(std::span<const float> obs, std::span<const float> action, double reward,
                       std::span<const float> next_obs, bool terminal);
  // The policy's action for obs while training (random during warm-up, else stochastic).
  Status ExploreAction(std::span<const float> obs, std::span<float> action);
  StatusOr<ContextResult> RunEpisodeIn(const tasks::Context& c, bool deterministic,
                                       int* transitions);
  Status MaybeEvaluateCurve(TrainerObserver* observer);

  TrainOptions options_;
  std::unique_ptr<sim::Task> task_;
  SeedPlan seeds_{};
  std::vector<tasks::Context> train_contexts_, validation_contexts_;
  int obs_dim_ = 0, action_dim_ = 0;
  std::unique_ptr<rl::SacLearner> learner_;
  std::unique_ptr<rl::ReplayBuffer> replay_;
  std::unique_ptr<Impl> impl_;
  Rng episode_rng_, explore_rng_, replay_rng_, update_rng_;
  int episodes_done_ = 0;
  int64_t env_steps_ = 0;
  std::vector<CurvePoint> curve_;
};

}  // namespace btrl::train
