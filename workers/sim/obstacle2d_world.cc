#include "workers/sim/obstacle2d_world.h"

namespace btrl::sim {

namespace o2d = tasks::obstacle2d;

Obstacle2dWorld::Obstacle2dWorld(bool budget_observed) : budget_observed_(budget_observed) {}

Status Obstacle2dWorld::Reset(const tasks::Context& c) {
  BTRL_RETURN_IF_ERROR(o2d::Space().Validate(c));
  context_ = c;
  obstacle_ = o2d::ObstacleOf(c);
  scene_.SetObstacle(obstacle_);
  position_ = o2d::kStart;
  last_distance_ = scene_.Distance(position_);
  steps_ = 0;
  budget_exhausted_ = false;
  pending_reward_ = 0;
  episode_return_ = 0;
  failure_ = tasks::Outcome::kRunning;
  outcome_ = tasks::Outcome::kRunning;
  clock_.SetMicros(0);
  trace_.clear();
  return Status::Ok();
}

bool Obstacle2dWorld::ExecuteWaypoint(o2d::Vec2 p) {
  if (steps_ >= o2d::kMaxSteps) {
    budget_exhausted_ = true;
    return false;
  }
  ++steps_;
  position_ = p;
  last_distance_ = scene_.Distance(p);
  const double r = o2d::WaypointReward(p, last_distance_);
  AddReward(r);
  if (record_trace_) trace_.push_back({p, last_distance_, r});
  return true;
}

bool Obstacle2dWorld::in_forbidden_region() const {
  return o2d::InForbiddenRegion(obstacle_, position_);
}

void Obstacle2dWorld::AddReward(double r) {
  pending_reward_ += r;
  episode_return_ += r;
}

rollout::TraceTable Obstacle2dWorld::Trace() const {
  rollout::TraceTable t;
  t.columns = {"x", "z", "d", "reward"};
  for (const WaypointRecord& w : trace_) t.rows.push_back({w.p.x, w.p.z, w.distance, w.reward});
  return t;
}

void Obstacle2dWorld::State(std::span<float> x) const {
  x[0] = static_cast<float>(position_.x);
  x[1] = static_cast<float>(position_.z);
  if (budget_observed_) x[2] = static_cast<float>(o2d::kMaxSteps - steps_) / o2d::kMaxSteps;
}

double Obstacle2dWorld::TakeReward() {
  const double r = pending_reward_;
  pending_reward_ = 0;
  return r;
}

void Obstacle2dWorld::Finish(bt::NodeStatus root) {
  if (outcome_ != tasks::Outcome::kRunning) return;
  if (root == bt::NodeStatus::kSuccess) {
    outcome_ = tasks::Outcome::kSuccess;
    AddReward(o2d::CompletionReward(steps_));
  } else if (failure_ != tasks::Outcome::kRunning) {
    outcome_ = failure_;  // a condition node said why
  } else if (budget_exhausted_ || steps_ >= o2d::kMaxSteps) {
    outcome_ = tasks::Outcome::kTimeout;
  } else {
    outcome_ = tasks::Outcome::kFailure;
  }
}

void Obstacle2dWorld::MarkFlatSuccess() {
  outcome_ = tasks::Outcome::kSuccess;
  AddReward(o2d::CompletionReward(steps_));
}

}  // namespace btrl::sim
