// FlatObstacle2dEnv: the flat SAC baseline's environment (SPEC.md §2.2) — no BT: each action
// [dx, dz] in [-b, b]^2 is one straight move executed as way-points 0.01 apart, with the same
// per-way-point rewards as obstacle2d. The episode succeeds when a way-point comes within 0.02 of
// G (then w_s * r_s is paid), ends on a collision, and is truncated (a time limit: bootstrapped,
// not terminal) when the 200-way-point budget is spent. A zero-length move (a zero action, or one
// pushing against the workspace edge) executes one way-point where the robot stands, so every
// action spends budget and an episode always ends.
//
// Observation: [h_o, w_o, x_o, x, z]. With budget_observed (sweep config flat_time_limit
// "observed", a departure from SPEC.md §2.2), a 6th entry, the fraction of the budget left
// ((200 - way-points) / 200), and the spent budget ends the episode as a terminal: the limit is
// then part of the state, so ending there is the task's end, not a truncation to bootstrap
// through. Without it the critic, not seeing the limit, values a state near G as the start of an
// endless stream of goal rewards, worth far more than the terminal completion reward
// (docs/results.md, "Flat SAC").
//
// The bound b is SPEC.md §2.2's 0.05 m unless the sweep config's flat_action_bound says otherwise
// (up to 0.5, the bound of one of the BT's MoveRelative ANs; a departure, docs/results.md).
//
// Thread safety: none.
#pragma once

#include <span>

#include "workers/rollout/flat_env.h"
#include "workers/sim/obstacle2d_world.h"

namespace btrl::sim {

using rollout::FlatStep;

class FlatObstacle2dEnv final : public rollout::FlatEnv {
 public:
  static constexpr int kObsDim = 5;  // without the budget
  static constexpr int kActionDim = 2;

  explicit FlatObstacle2dEnv(bool budget_observed = false, double move_bound = tasks::obstacle2d::kFlatMoveBound)
      : budget_observed_(budget_observed), move_bound_(move_bound) {}

  int obs_dim() const override { return kObsDim + (budget_observed_ ? 1 : 0); }
  int action_dim() const override { return kActionDim; }
  Status Reset(const tasks::Context& c) override;
  void Observe(std::span<float> obs) const override;
  // action in [-1, 1]^2 (rescaled to +-move_bound m); must not be called after done().
  FlatStep Step(std::span<const float> action) override;

  Obstacle2dWorld& world() { return world_; }
  tasks::Outcome outcome() const override { return world_.outcome(); }
  int steps() const override { return world_.steps(); }

 private:
  bool budget_observed_;
  double move_bound_;
  Obstacle2dWorld world_;
};

}  // namespace btrl::sim
