#include "workers/robot/safe_robot.h"

#include <cstdio>

namespace btrl::robot {
namespace {

std::string Format(const char* fmt, double a, double b, double c = 0, double d = 0, double e = 0,
                   double f = 0) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), fmt, a, b, c, d, e, f);
  return buf;
}

}  // namespace

SafeRobot::SafeRobot(Robot& inner, const Clock& clock, SafetyLimits limits)
    : inner_(inner), clock_(clock), limits_(limits) {}

Status SafeRobot::Trip(std::string reason) {
  inner_.Stop();
  if (!tripped_) {
    tripped_ = true;
    reason_ = "safety: " + std::move(reason);
  }
  return FailedPreconditionError(reason_);
}

Status SafeRobot::CheckGoal(Vec2 g) {
  if (tripped_) return Trip("");
  const SafetyLimits& l = limits_;
  if (!std::isfinite(g.x) || !std::isfinite(g.z) || g.x < l.x_min || g.x > l.x_max ||
      g.z < l.z_min || g.z > l.z_max) {
    return Trip(Format("goal (%.4f, %.4f) m is outside the workspace x in [%.3f, %.3f], z in "
                       "[%.3f, %.3f]",
                       g.x, g.z, l.x_min, l.x_max, l.z_min, l.z_max));
  }
  return Status::Ok();
}

Status SafeRobot::Command(const CartesianCommand& c) {
  BTRL_RETURN_IF_ERROR(CheckGoal(c.goal));
  const SafetyLimits& l = limits_;
  if (!(c.stiffness.x >= 0 && c.stiffness.x <= l.max_stiffness && c.stiffness.z >= 0 &&
        c.stiffness.z <= l.max_stiffness)) {
    return Trip(Format("stiffness (%.1f, %.1f) N/m is outside [0, %.1f]", c.stiffness.x,
                       c.stiffness.z, l.max_stiffness));
  }
  return inner_.Command(c);
}

StatusOr<RobotState> SafeRobot::State() {
  if (tripped_) return Trip("");
  StatusOr<RobotState> s = inner_.State();
  if (!s.ok()) return s.status();
  const int64_t age = clock_.NowMicros() - s->stamp_micros;
  if (age > limits_.max_state_age_micros) {
    return Trip(Format("the robot state is stale: %.1f ms old, the limit is %.1f ms", age / 1e3,
                       limits_.max_state_age_micros / 1e3));
  }
  const double f = Norm(s->force);
  if (!(f <= limits_.max_force)) {
    return Trip(Format("force %.2f N exceeds the limit %.2f N", f, limits_.max_force));
  }
  const double v = Norm(s->velocity);
  if (!(v <= limits_.max_speed)) {
    return Trip(Format("speed %.3f m/s exceeds the limit %.3f m/s", v, limits_.max_speed));
  }
  return s;
}

void SafeRobot::Rearm() {
  tripped_ = false;
  reason_.clear();
}

}  // namespace btrl::robot
