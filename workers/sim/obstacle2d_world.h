// Obstacle2dWorld: one obstacle2d episode (SPEC.md §2.1): the robot's position, the way-points it
// executed, the rewards they earned and how the episode ended. The BT nodes of
// obstacle2d_nodes.h act on it; the flat-SAC environment drives it directly.
//
// A world is reused across episodes (Reset): its Bullet scene is built once.
// Thread safety: none.
#pragma once

#include <memory>
#include <vector>

#include "core/common/clock.h"
#include "core/tasks/obstacle2d_rules.h"
#include "workers/rollout/episode_world.h"
#include "workers/sim/obstacle_scene.h"

namespace btrl::sim {

struct WaypointRecord {
  tasks::obstacle2d::Vec2 p;
  double distance;  // d(p)
  double reward;    // r_g + r_c
};

class Obstacle2dWorld final : public rollout::EpisodeWorld {
 public:
  // Simulated time per tick: one way-point per 10 ms (1 m/s at 0.01 m spacing).
  static constexpr int64_t kTickMicros = 10000;

  // budget_observed: State() also gives the way-point budget left, (200 - way-points) / 200
  // (sweep config observe_budget; SPEC.md §2.1's state is x, z).
  explicit Obstacle2dWorld(bool budget_observed = false);

  // Starts an episode in context c = [h_o, w_o, x_o]; an out-of-range context is an error and
  // leaves the world as it was.
  Status Reset(const tasks::Context& c) override;
  // Keep the executed way-points (for `btrl rollout`); off by default.
  void set_record_trace(bool on) { record_trace_ = on; }

  // Executes the next way-point at p (already inside the workspace): the robot moves there, d(p) is
  // queried and r_g + r_c accrues. Returns false, without moving, when the way-point budget
  // (200) is spent; the episode then ends as a timeout.
  bool ExecuteWaypoint(tasks::obstacle2d::Vec2 p);

  tasks::obstacle2d::Vec2 position() const { return position_; }
  const tasks::obstacle2d::Obstacle& obstacle() const { return obstacle_; }
  // The last executed way-point overlaps the obstacle (d < robot radius).
  bool colliding() const { return last_distance_ < tasks::obstacle2d::kRobotRadius; }
  bool in_forbidden_region() const;
  // Set by the condition node that failed, so Finish() names the right cause.
  void MarkFailure(tasks::Outcome why) { failure_ = why; }
  // Flat SAC: the episode succeeded without the tree (|p - G| <= tolerance).
  void MarkFlatSuccess();

  const std::vector<WaypointRecord>& trace() const { return trace_; }
  double episode_return() const override { return episode_return_; }

  // EpisodeWorld.
  const tasks::Context& context() const override { return context_; }
  int state_dim() const override { return budget_observed_ ? 3 : 2; }
  void State(std::span<float> x) const override;
  std::vector<std::string> StateNames() const override {
    if (budget_observed_) return {"x", "z", "budget_left"};
    return {"x", "z"};
  }
  void RecordTrace(bool on) override { record_trace_ = on; }
  // Columns x, z, d (distance to the obstacle), reward (r_g + r_c) per way-point.
  rollout::TraceTable Trace() const override;
  double TakeReward() override;
  void AfterTick() override { clock_.AdvanceMicros(kTickMicros); }
  void Finish(bt::NodeStatus root) override;
  tasks::Outcome outcome() const override { return outcome_; }
  const Clock& clock() const override { return clock_; }
  int steps() const override { return steps_; }

 private:
  void AddReward(double r);

  bool budget_observed_ = false;
  ObstacleScene scene_;
  tasks::Context context_;
  tasks::obstacle2d::Obstacle obstacle_{};
  tasks::obstacle2d::Vec2 position_ = tasks::obstacle2d::kStart;
  double last_distance_ = 1e9;
  int steps_ = 0;
  bool budget_exhausted_ = false;
  double pending_reward_ = 0;
  double episode_return_ = 0;
  tasks::Outcome failure_ = tasks::Outcome::kRunning;  // kRunning: no cause marked
  tasks::Outcome outcome_ = tasks::Outcome::kRunning;
  ManualClock clock_;
  bool record_trace_ = false;
  std::vector<WaypointRecord> trace_;
};

}  // namespace btrl::sim
