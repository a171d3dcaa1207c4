// The upper-level side of a BT episode: ParameterSources that choose a parameterized Action Node's
// theta, and the transitions they record for off-policy learning (SPEC.md §1, §2.1, §2.3).
//
//  - StepBasedSource (BT-SAC, the paper's method): each time AN i starts, observes
//    o = [c, i, x] and asks the policy for theta_hat in [-1, 1]^p; AN i uses its first m^i
//    components, rescaled to their bounds. One transition per parameterized AN; its reward is
//    everything earned until the next parameterized AN starts (following non-parameterized ANs and
//    the completion reward included); the first one also gets what was earned before it (a
//    non-parameterized AN that ran first). c is read when the AN starts, so a world may measure
//    it during the episode (EpisodeWorld::context_known()).
//  - EpisodeBasedSource: observes o = c once, at the first parameterized AN, and asks for all m
//    components at once; one transition per episode with the whole return.
//  - FixedThetaSource: a given m-vector (rollouts, BT-BO, benchmarks).
//
// Every episode transition ends terminal: a BT episode ends by success, collision, a forbidden
// region or the exhausted way-point budget, all of which end the task, not a time limit of ours.
//
// Thread safety: none; one episode at a time.
#pragma once

#include <span>
#include <vector>

#include "core/bt/parameter_source.h"
#include "core/bt/parameter_space.h"
#include "workers/rollout/episode_world.h"

namespace btrl::rollout {

// Chooses an action in [-1, 1]^dim for an observation.
class Policy {
 public:
  virtual ~Policy() = default;
  virtual Status Act(std::span<const float> obs, std::span<float> action) = 0;
};

struct Transition {
  std::vector<float> obs;
  std::vector<float> action;  // in [-1, 1]
  double reward = 0;          // unscaled
  std::vector<float> next_obs;
  bool terminal = false;
  int an_index = 0;           // the parameterized AN that chose the action (0: episode-based)
  int index = 0;              // 0-based position in its episode (the replay key with the episode)
};

// Maps a policy action a in [-1, 1] onto [lo, hi] as SB3 unscales actions.
inline double Unscale(double a, double lo, double hi) { return lo + 0.5 * (a + 1.0) * (hi - lo); }
inline double Scale(double v, double lo, double hi) { return 2.0 * (v - lo) / (hi - lo) - 1.0; }

// Receives each transition as soon as it is complete — before the policy acts again — so a learner
// can take its gradient step between two actions of one episode, exactly as SB3 steps an env.
class TransitionSink {
 public:
  virtual ~TransitionSink() = default;
  virtual Status Accept(const Transition& t) = 0;
};

// How the upper-level observation encodes the AN index i (SPEC.md §2.1).
enum class IndexEncoding {
  kScalar,  // one value i = 1..n, as in the paper
  kOneHot,  // n values, 1 at position i - 1 (all zero for "no next AN")
};

class StepBasedSource : public bt::ParameterSource {
 public:
  // The observation is [c (context dim), i (1 value, or n one-hot), x (state dim)].
  StepBasedSource(const bt::ParameterSpace& space, int context_dim, int state_dim,
                  IndexEncoding encoding = IndexEncoding::kScalar);

  static int ObsDim(int context_dim, int num_actions, int state_dim, IndexEncoding encoding) {
    return context_dim + (encoding == IndexEncoding::kOneHot ? num_actions : 1) + state_dim;
  }
  int obs_dim() const { return obs_dim_; }
  int action_dim() const { return space_.max_components(); }

  // Starts an episode in `world` with `policy` (both must outlive it); sink may be null.
  void BeginEpisode(EpisodeWorld* world, Policy* policy, TransitionSink* sink = nullptr);
  // Closes the open transition after world.Finish() (collects the remaining reward) and hands it
  // to the sink.
  Status EndEpisode();
  // Ends an episode that failed or was stopped: the open transition is dropped, the sink hears
  // nothing more.
  void AbandonEpisode();
  // The transitions of the current/last episode, in order.
  const std::vector<Transition>& transitions() const { return transitions_; }

  Status SelectParameters(const bt::ParameterizedAction& an, std::span<double> theta) override;

 private:
  void Observe(int an_index, std::vector<float>* obs) const;

  const bt::ParameterSpace& space_;
  int context_dim_, state_dim_;
  IndexEncoding encoding_;
  int index_dim_, obs_dim_;
  EpisodeWorld* world_ = nullptr;
  Policy* policy_ = nullptr;
  TransitionSink* sink_ = nullptr;
  std::vector<Transition> transitions_;
  std::vector<float> action_;
};

class EpisodeBasedSource : public bt::ParameterSource {
 public:
  EpisodeBasedSource(const bt::ParameterSpace& space, int context_dim);

  int obs_dim() const { return context_dim_; }
  int action_dim() const { return space_.total_components(); }

  void BeginEpisode(EpisodeWorld* world, Policy* policy, TransitionSink* sink = nullptr);
  Status EndEpisode();
  void AbandonEpisode();
  // Empty if no parameterized AN ran.
  const std::vector<Transition>& transitions() const { return transitions_; }

  Status SelectParameters(const bt::ParameterizedAction& an, std::span<double> theta) override;

 private:
  const bt::ParameterSpace& space_;
  int context_dim_;
  EpisodeWorld* world_ = nullptr;
  Policy* policy_ = nullptr;
  TransitionSink* sink_ = nullptr;
  std::vector<Transition> transitions_;
};

class FixedThetaSource : public bt::ParameterSource {
 public:
  // theta: m values in the parameter space's component order, in task units (not [-1, 1]).
  FixedThetaSource(const bt::ParameterSpace& space, std::vector<double> theta);
  Status SelectParameters(const bt::ParameterizedAction& an, std::span<double> theta) override;

 private:
  const bt::ParameterSpace& space_;
  std::vector<double> theta_;
};

}  // namespace btrl::rollout
