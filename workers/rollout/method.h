// Method: how a learning method runs an episode of a task — what its policy observes, which
// actions it takes, which transitions it records (SPEC.md §1-§3) — behind one interface, so the
// trainer, the learner service and the workers never switch on a method name.
//
//   bt-sac          the paper's step-based upper level pi_up(c, i, x) -> theta_hat^i: one action
//                   and one transition per parameterized AN (StepBasedSource)
//   bt-sac-episode  the episode-based baseline pi(c) -> theta: one action, one transition per
//                   episode (EpisodeBasedSource)
//   sac             flat SAC on the task's FlatEnv: one action per motion step
//   bt-bo           BT-BO (SPEC.md §3): Bayesian optimisation of theta per context; its episodes
//                   run exactly as bt-sac-episode's (one decision pi(c) -> theta, one transition
//                   whose reward is the episode return), only the learner differs
//
// Which learner trains a method's policy is the method's LearnerKind; services/train builds it.
//
// An EpisodeActor is a method bound to a task, owning one world; it runs one episode at a time.
// Thread safety: Method objects are immutable singletons; an EpisodeActor is for one thread.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/status.h"
#include "core/tasks/context.h"
#include "core/tasks/outcome.h"
#include "workers/rollout/task.h"
#include "workers/rollout/upper_level.h"

namespace btrl::rollout {

struct MethodOptions {
  bool one_hot_index = false;  // bt-sac: the AN index one-hot instead of a scalar (SPEC.md §2.1)
};

struct EpisodeResult {
  double episode_return = 0;  // unscaled
  tasks::Outcome outcome = tasks::Outcome::kRunning;
  int steps = 0;              // motion steps (way-points)
  int transitions = 0;        // handed to the sink
  std::string reason;         // why it failed, if the world says (EpisodeWorld::outcome_reason)
};

// What learns a method's policy from its transitions (services/train/learner.h builds it).
enum class LearnerKind {
  kSac,                    // Soft Actor-Critic from a replay buffer (services/train/run_learner.h)
  kBayesianOptimisation,   // a Bayesian optimiser per training context (services/train/bo_learner.h)
};

class EpisodeActor {
 public:
  virtual ~EpisodeActor() = default;
  virtual int obs_dim() const = 0;
  virtual int action_dim() const = 0;
  // Runs one episode in context c. The policy is asked for each action; `sink` (may be null)
  // receives each transition as soon as it is complete, before the policy acts again. If `stop`
  // becomes true the running motion is halted and the episode ends with Cancelled. A policy or
  // sink error halts the tree and is returned.
  virtual StatusOr<EpisodeResult> Run(const tasks::Context& c, Policy& policy, TransitionSink* sink,
                                      const std::atomic<bool>* stop = nullptr) = 0;
};

class Method {
 public:
  virtual ~Method() = default;
  virtual std::string_view name() const = 0;
  virtual LearnerKind learner_kind() const { return LearnerKind::kSac; }
  // Whether this method can run on `task` (a flat env exists; the tree has parameters), naming
  // what is missing.
  virtual Status Supports(const Task& task) const = 0;
  virtual StatusOr<std::unique_ptr<EpisodeActor>> NewActor(const Task& task,
                                                            const MethodOptions& options) const = 0;
};

// The built-in methods by name; unknown names are an error listing the known ones.
StatusOr<const Method*> FindMethod(std::string_view name);
std::vector<std::string> MethodNames();

}  // namespace btrl::rollout
