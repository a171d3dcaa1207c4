// FlatObstacle2dEnv: the flat SAC baseline's environment (SPEC.md §2.2) — no BT: each action
// [dx, dz] in [-0.05, 0.05]^2 is one straight move executed as way-points 0.01 apart, with the same
// per-way-point rewards as obstacle2d. The episode succeeds when a way-point comes within 0.02 of
// G (then w_s * r_s is paid), ends on a collision, and is truncated (a time limit: bootstrapped,
// not terminal) when the 200-way-point budget is spent. A zero-length move (a zero action, or one
// pushing against the workspace edge) executes one way-point where the robot stands, so every
// action spends budget and an episode always ends.
//
// Observation: [h_o, w_o, x_o, x, z]. Thread safety: none.
#pragma once

#include <span>

#include "workers/rollout/flat_env.h"
#include "workers/sim/obstacle2d_world.h"

namespace btrl::sim {

using rollout::FlatStep;

class FlatObstacle2dEnv final : public rollout::FlatEnv {
 public:
  static constexpr int kObsDim = 5;
  static constexpr int kActionDim = 2;

  int obs_dim() const override { return kObsDim; }
  int action_dim() const override { return kActionDim; }
  Status Reset(const tasks::Context& c) override;
  void Observe(std::span<float> obs) const override;
  // action in [-1, 1]^2 (rescaled to +-0.05 m); must not be called after done().
  FlatStep Step(std::span<const float> action) override;

  Obstacle2dWorld& world() { return world_; }
  tasks::Outcome outcome() const override { return world_.outcome(); }
  int steps() const override { return world_.steps(); }

 private:
  Obstacle2dWorld world_;
};

}  // namespace btrl::sim
