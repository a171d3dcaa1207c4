#include "workers/sim/flat_obstacle2d_env.h"

#include <algorithm>

#include "core/common/logging.h"

namespace btrl::sim {

namespace o2d = tasks::obstacle2d;

Status FlatObstacle2dEnv::Reset(const tasks::Context& c) { return world_.Reset(c); }

void FlatObstacle2dEnv::Observe(std::span<float> obs) const {
  const tasks::Context& c = world_.context();
  for (int k = 0; k < 3; ++k) obs[k] = static_cast<float>(c[k]);
  world_.State(obs.subspan(3, 2));
  if (budget_observed_) {
    obs[5] = static_cast<float>(o2d::kMaxSteps - world_.steps()) / static_cast<float>(o2d::kMaxSteps);
  }
}

FlatStep FlatObstacle2dEnv::Step(std::span<const float> action) {
  BTRL_CHECK(world_.outcome() == tasks::Outcome::kRunning) << "Step after the episode ended";
  const o2d::Vec2 from = world_.position();
  const o2d::Vec2 to = o2d::ClampToWorkspace(
      {from.x + move_bound_ * action[0], from.z + move_bound_ * action[1]});
  // A zero-length move (a zero action, or pushing against the workspace edge) still takes one
  // controller step: one way-point where the robot stands, so every step spends budget.
  const int n = std::max(1, o2d::WaypointCount(o2d::Norm(to - from)));
  FlatStep step;
  for (int k = 1; k <= n; ++k) {
    if (!world_.ExecuteWaypoint(o2d::Waypoint(from, to, k, n))) break;
    if (world_.colliding()) {
      world_.MarkFailure(tasks::Outcome::kCollision);
      world_.Finish(bt::NodeStatus::kFailure);
      step.terminal = true;
      break;
    }
    if (o2d::Norm(world_.position() - o2d::kGoal) <= o2d::kFlatGoalTolerance) {
      world_.MarkFlatSuccess();
      step.terminal = true;
      break;
    }
  }
  if (!step.terminal && world_.steps() >= o2d::kMaxSteps) {
    world_.Finish(bt::NodeStatus::kFailure);  // budget spent: outcome timeout
    (budget_observed_ ? step.terminal : step.truncated) = true;
  }
  step.reward = world_.TakeReward();
  return step;
}

}  // namespace btrl::sim
