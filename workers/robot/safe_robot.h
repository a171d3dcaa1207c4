// SafeRobot: a Robot wrapper that enforces safety limits on every command and every state it
// passes on — the goal inside a workspace box, the measured speed and force under their maxima, the
// state no older than a maximum age. The first violation stops the inner robot (Stop()) and latches:
// from then on every command is refused and every State() call fails, each with the reason of the
// first violation ("safety: force 41.2 N exceeds the limit 30 N"), until Rearm() at the next
// episode. So a tree whose nodes go through a SafeRobot cannot keep a motion running after a trip.
//
// Thread safety: none; used by the thread ticking one tree.
#pragma once

#include <string>

#include "core/common/clock.h"
#include "workers/robot/robot.h"

namespace btrl::robot {

struct SafetyLimits {
  // Workspace: a commanded goal must lie in [x_min, x_max] x [z_min, z_max] [m].
  double x_min = -0.05, x_max = 0.50;
  double z_min = -0.05, z_max = 0.40;
  double max_speed = 0.50;                // measured |v| [m/s]
  double max_force = 30.0;                // measured |F| [N]
  double max_stiffness = 3000.0;          // commanded K per axis [N/m]
  int64_t max_state_age_micros = 50000;   // now - stamp of a state [us]
};

class SafeRobot final : public Robot {
 public:
  // inner and clock must outlive this. The clock is the one the inner robot stamps states with.
  SafeRobot(Robot& inner, const Clock& clock, SafetyLimits limits = {});

  // A refused command (goal outside the workspace, stiffness out of range, or after a trip) stops
  // the inner robot and returns FailedPrecondition naming the violation.
  Status Command(const CartesianCommand& command) override;
  // The inner state if it is within the limits; otherwise stops, latches and returns
  // FailedPrecondition with the reason (also the inner robot's own errors, passed on unlatched).
  StatusOr<RobotState> State() override;
  // Checks a goal a motion is about to stream way-points towards, without commanding it: outside
  // the workspace it trips as Command() would, so the motion never starts.
  Status CheckGoal(Vec2 goal);
  void Stop() override { inner_.Stop(); }

  bool tripped() const { return tripped_; }
  // The first violation's message; empty if none.
  const std::string& reason() const { return reason_; }
  // Clears a trip (a new episode, after the operator or the simulator reset the scene).
  void Rearm();
  const SafetyLimits& limits() const { return limits_; }

 private:
  Status Trip(std::string reason);

  Robot& inner_;
  const Clock& clock_;
  SafetyLimits limits_;
  bool tripped_ = false;
  std::string reason_;
};

}  // namespace btrl::robot
