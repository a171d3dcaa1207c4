// PivotingWorld: one pivoting-sim episode (SPEC.md §2.4) — the Bullet scene with its
// impedance-controlled finger behind a SafeRobot, the measured context x_1, the box's tilt, the
// rewards of the finished motions and how the episode ended. The BT nodes of pivoting_nodes.h act
// on it.
//
// Time: a tree tick is kTickMicros (10 ms) of simulated time, i.e. 10 control steps of 1 ms; after
// every control step the safety limits are checked on the fresh state (so a force spike is caught
// at 1 kHz) and the box's tilt is tracked for the box-dropped condition.
//
// Reset(c) takes c = [L], a dataset box (tasks::pivoting::BoxIndex); context() is [x_1], known
// once ContactDetected() was called (NaN before).
// A world is reused across episodes; each Reset rebuilds the Bullet scene. Thread safety: none.
//
// On hardware (PivotingHardware, the `pivoting-hw` task of a hardware worker) the same nodes act
// on a robot behind the robot bridge instead of the scene: Reset(c) hands the box to `prepare`
// (the operator places it), a tick is 10 ms of wall time (AfterTick waits for it), the safety
// limits are checked once per tick on the newest state (the robot streams at 1 kHz; its own
// limits act in between), and the box's tilt comes from `box_tilt` (a simulated robot reports
// it). A robot that cannot see the box leaves the judgement to the operator (`operator_drop`,
// `operator_judge`); without those either the box never counts as dropped and success cannot be
// judged.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/common/clock.h"
#include "core/tasks/pivoting_rules.h"
#include "workers/robot/safe_robot.h"
#include "workers/rollout/episode_world.h"
#include "workers/sim/pivoting_scene.h"

namespace btrl::sim {

struct PivotingOptions {
  PivotingPhysics physics;
  robot::SafetyLimits limits;
  double speed = 0.05;   // the motions' way-point speed [m/s]
  int settle_ticks = 20; // ticks a motion waits at its target before it succeeds
};

// A robot in place of the Bullet scene; every member is required and must outlive the world.
struct PivotingHardware {
  robot::Robot* robot = nullptr;   // the robot (a BridgeRobot)
  const Clock* clock = nullptr;    // the clock its states are stamped on (wall time)
  // Sets up an episode with the box of length L [m] (the operator places it); an error ends the
  // episode before it starts.
  std::function<Status(double length)> prepare;
  // The box's rotation about y [rad] if the robot can see it.
  std::function<std::optional<double>()> box_tilt;
  // Blocks until `deadline_micros` on `clock` (one tick of wall time).
  std::function<void(int64_t deadline_micros)> sleep_until;
  // Optional, used only while box_tilt() is nullopt. Polled once per tick: true once the operator
  // says the box dropped (the tree then fails as on a detected drop).
  std::function<bool()> operator_drop;
  // Optional, likewise: asked when the tree succeeded whether the box ended standing on its end
  // against the wall; blocks until answered; nullopt when no answer can come (the worker stops).
  std::function<std::optional<bool>()> operator_judge;
};

class PivotingWorld final : public rollout::EpisodeWorld {
 public:
  static constexpr int64_t kTickMicros = 10000;
  static constexpr int kStepsPerTick = 10;

  explicit PivotingWorld(PivotingOptions options = {});
  // On hardware (see above).
  PivotingWorld(PivotingOptions options, PivotingHardware hardware);

  // c = [L] of a dataset box; anything else is an error naming it and changes nothing.
  Status Reset(const tasks::Context& c) override;

  // The robot the nodes command: the finger behind the safety limits.
  robot::SafeRobot& robot() { return safe_; }
  const PivotingOptions& options() const { return options_; }
  const PivotingScene& scene() const { return scene_; }
  // Fixes c = [x_1] at the finger's current x the first time it is called.
  void ContactDetected();
  // A motion ended (completed or halted): accrues MotionReward(end x, commanded length).
  void MotionFinished(robot::Vec2 from, robot::Vec2 goal);
  // Ground truth from the simulator; on a robot its reported tilt, or the operator's word.
  bool box_dropped() const;
  bool operator_saw_drop() const { return operator_drop_; }
  double box_tilt() const;
  double max_box_tilt() const { return max_tilt_; }
  // Set by the node that failed, so Finish() names the cause.
  void MarkFailure(tasks::Outcome why, std::string reason);

  // EpisodeWorld.
  const tasks::Context& context() const override { return context_; }
  bool context_known() const override { return context_known_; }
  int state_dim() const override { return 2; }
  void State(std::span<float> x) const override;
  std::vector<std::string> StateNames() const override { return {"x", "z"}; }
  void RecordTrace(bool on) override { record_trace_ = on; }
  // Per tick: t [s], x, z, goal_x, goal_z, fx, fz, tilt [deg].
  rollout::TraceTable Trace() const override { return trace_; }
  double TakeReward() override;
  double episode_return() const override { return episode_return_; }
  void AfterTick() override;
  void Finish(bt::NodeStatus root) override;
  tasks::Outcome outcome() const override { return outcome_; }
  std::string outcome_reason() const override { return reason_; }
  const Clock& clock() const override { return hw_ ? *hw_->clock : clock_; }
  int steps() const override { return steps_; }  // control steps (1 ms)

  // The finger's last measured position (unchecked by the safety limits).
  robot::Vec2 finger() const;

 private:
  void AddReward(double r);

  PivotingOptions options_;
  PivotingScene scene_;
  ManualClock clock_;
  std::optional<PivotingHardware> hw_;
  int64_t next_tick_ = 0;  // hardware: the next tick's deadline on hw_->clock
  double last_tilt_ = 0;   // hardware: the newest tilt reported
  bool operator_drop_ = false;  // hardware without a tilt: the operator said the box dropped
  robot::SafeRobot safe_;
  tasks::Context context_{0.0};
  bool context_known_ = false;
  double max_tilt_ = 0;
  int steps_ = 0;
  double pending_reward_ = 0, episode_return_ = 0;
  tasks::Outcome failure_ = tasks::Outcome::kRunning;
  tasks::Outcome outcome_ = tasks::Outcome::kRunning;
  std::string reason_;
  bool record_trace_ = false;
  rollout::TraceTable trace_;
};

}  // namespace btrl::sim
