// FlatEnv: a task's environment without a Behavior Tree, for the flat-SAC baseline: the policy's
// action is one low-level motion per step (SPEC.md §2.2 for obstacle2d).
//
// Thread safety: none; one episode, one thread.
#pragma once

#include <span>

#include "core/common/status.h"
#include "core/tasks/context.h"
#include "core/tasks/outcome.h"

namespace btrl::rollout {

struct FlatStep {
  double reward = 0;       // unscaled
  bool terminal = false;   // the task ended (success, collision): no bootstrap
  bool truncated = false;  // a time limit ended it: bootstrap
  bool done() const { return terminal || truncated; }
};

class FlatEnv {
 public:
  virtual ~FlatEnv() = default;
  virtual int obs_dim() const = 0;
  virtual int action_dim() const = 0;
  // An invalid context is an error naming the dimension and changes nothing.
  virtual Status Reset(const tasks::Context& c) = 0;
  virtual void Observe(std::span<float> obs) const = 0;
  // action in [-1, 1]^action_dim; must not be called after done().
  virtual FlatStep Step(std::span<const float> action) = 0;
  virtual tasks::Outcome outcome() const = 0;
  virtual int steps() const = 0;  // motion steps executed (way-points)
};

}  // namespace btrl::rollout
