#include "workers/sim/pivoting_world.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/common/logging.h"

namespace btrl::sim {

namespace piv = tasks::pivoting;

namespace {

std::string Degrees(double rad) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.1f deg", rad * 180.0 / M_PI);
  return buf;
}

}  // namespace

PivotingWorld::PivotingWorld(PivotingOptions options)
    : options_(options), scene_(options.physics), safe_(scene_, clock_, options.limits) {}

PivotingWorld::PivotingWorld(PivotingOptions options, PivotingHardware hardware)
    : options_(options),
      scene_(options.physics),
      hw_(std::move(hardware)),
      safe_(*hw_->robot, *hw_->clock, options.limits) {
  BTRL_CHECK(hw_->robot != nullptr && hw_->clock != nullptr && hw_->prepare && hw_->box_tilt && hw_->sleep_until)
      << "PivotingHardware needs every member";
}

double PivotingWorld::box_tilt() const { return hw_ ? last_tilt_ : scene_.box_tilt(); }

Status PivotingWorld::Reset(const tasks::Context& c) {
  BTRL_RETURN_IF_ERROR(piv::SetupSpace().Validate(c));
  BTRL_ASSIGN_OR_RETURN(const int box, piv::BoxIndex(c[0]));
  const double length = piv::kBoxLengths[box];
  if (hw_) {
    BTRL_RETURN_IF_ERROR(hw_->prepare(length));
    next_tick_ = hw_->clock->NowMicros() + kTickMicros;
    last_tilt_ = hw_->box_tilt().value_or(0.0);
    operator_drop_ = false;
  } else {
    scene_.Reset(length, piv::BoxMass(length), {piv::kStartX, piv::kStartZ});
    clock_.SetMicros(scene_.micros());
  }
  safe_.Rearm();
  context_ = {std::numeric_limits<double>::quiet_NaN()};
  context_known_ = false;
  max_tilt_ = 0;
  steps_ = 0;
  pending_reward_ = episode_return_ = 0;
  failure_ = outcome_ = tasks::Outcome::kRunning;
  reason_.clear();
  trace_ = {};
  if (record_trace_) trace_.columns = {"t", "x", "z", "goal_x", "goal_z", "fx", "fz", "tilt_deg"};
  return Status::Ok();
}

robot::Vec2 PivotingWorld::finger() const {
  if (hw_) {
    auto s = hw_->robot->State();
    return s.ok() ? s->position : robot::Vec2{std::numeric_limits<double>::quiet_NaN(), 0};
  }
  return scene_.Measure().position;
}

void PivotingWorld::ContactDetected() {
  if (context_known_) return;
  context_ = {finger().x};
  context_known_ = true;
}

void PivotingWorld::MotionFinished(robot::Vec2 from, robot::Vec2 goal) {
  AddReward(piv::MotionReward(finger().x, robot::Norm(goal - from)));
}

bool PivotingWorld::box_dropped() const { return operator_drop_ || piv::BoxDropped(max_tilt_, box_tilt()); }

void PivotingWorld::MarkFailure(tasks::Outcome why, std::string reason) {
  if (failure_ != tasks::Outcome::kRunning) return;  // the first cause wins
  failure_ = why;
  reason_ = std::move(reason);
}

void PivotingWorld::State(std::span<float> x) const {
  const robot::Vec2 p = finger();
  x[0] = static_cast<float>(p.x);
  x[1] = static_cast<float>(p.z);
}

void PivotingWorld::AddReward(double r) {
  pending_reward_ += r;
  episode_return_ += r;
}

double PivotingWorld::TakeReward() {
  const double r = pending_reward_;
  pending_reward_ = 0;
  return r;
}

void PivotingWorld::AfterTick() {
  if (hw_) {
    hw_->sleep_until(next_tick_);
    // Behind by more than a tick (a slow policy answer): start counting again from now.
    const int64_t now = hw_->clock->NowMicros();
    next_tick_ = std::max(next_tick_ + kTickMicros, now);
    steps_ += kStepsPerTick;
    if (std::optional<double> t = hw_->box_tilt()) {
      last_tilt_ = *t;
    } else if (hw_->operator_drop && !operator_drop_) {
      operator_drop_ = hw_->operator_drop();
    }
    max_tilt_ = std::fmax(max_tilt_, last_tilt_);
    if (!safe_.tripped()) {
      auto s = safe_.State();
      if (!s.ok()) MarkFailure(tasks::Outcome::kSafetyStop, safe_.tripped() ? safe_.reason() : s.status().message());
    }
    if (record_trace_) {
      auto s = hw_->robot->State();
      if (s.ok()) {
        trace_.rows.push_back({now / 1e6, s->position.x, s->position.z, std::nan(""), std::nan(""), s->force.x,
                               s->force.z, last_tilt_ * 180.0 / M_PI});
      }
    }
    return;
  }
  for (int k = 0; k < kStepsPerTick; ++k) {
    scene_.Step();
    ++steps_;
    clock_.SetMicros(scene_.micros());
    max_tilt_ = std::fmax(max_tilt_, scene_.box_tilt());
    // The limits are checked at the control rate; a trip stops the finger and latches, and the
    // next motion tick fails with its reason.
    if (!safe_.tripped()) {
      auto s = safe_.State();
      if (!s.ok()) MarkFailure(tasks::Outcome::kSafetyStop, safe_.reason());
    }
  }
  if (record_trace_) {
    const robot::RobotState s = scene_.Measure();
    trace_.rows.push_back({clock_.NowMicros() / 1e6, s.position.x, s.position.z, scene_.goal().x,
                           scene_.goal().z, s.force.x, s.force.z,
                           scene_.box_tilt() * 180.0 / M_PI});
  }
}

void PivotingWorld::Finish(bt::NodeStatus root) {
  if (outcome_ != tasks::Outcome::kRunning) return;
  if (safe_.tripped()) {
    outcome_ = tasks::Outcome::kSafetyStop;
    reason_ = safe_.reason();
    return;
  }
  if (failure_ != tasks::Outcome::kRunning) {
    outcome_ = failure_;
    return;
  }
  if (root != bt::NodeStatus::kSuccess) {
    outcome_ = tasks::Outcome::kFailure;
    reason_ = "the tree failed";
    return;
  }
  if (hw_ && !hw_->box_tilt().has_value()) {
    // The robot cannot see the box: the operator judges it; the finger's end is measured.
    const std::optional<bool> standing = hw_->operator_judge ? hw_->operator_judge() : std::nullopt;
    outcome_ = tasks::Outcome::kFailure;
    if (!standing.has_value()) {
      reason_ = hw_->operator_judge ? "the operator did not judge the box" :
                                      "the robot does not report the box's tilt: success cannot be judged";
      return;
    }
    const double x = finger().x;
    if (*standing && std::fabs(x - piv::kGoalX) <= piv::kGoalTolerance) {
      outcome_ = tasks::Outcome::kSuccess;
      AddReward(piv::kCompletionReward);
      return;
    }
    char buf[160];
    std::snprintf(buf, sizeof(buf), "%s, the finger at x = %.4f m (x_4 = %.3f +- %.3f)",
                  *standing ? "the operator judged the box standing" : "the operator judged the box not standing", x,
                  piv::kGoalX, piv::kGoalTolerance);
    reason_ = buf;
    return;
  }
  const double x = finger().x, tilt = box_tilt();
  if (piv::Succeeded(x, tilt, box_dropped())) {
    outcome_ = tasks::Outcome::kSuccess;
    AddReward(piv::kCompletionReward);
    return;
  }
  outcome_ = tasks::Outcome::kFailure;
  char buf[160];
  std::snprintf(buf, sizeof(buf), "the tree finished with the box at %s (needs %s) and the finger at "
                "x = %.4f m (x_4 = %.3f +- %.3f)", Degrees(tilt).c_str(),
                Degrees(piv::kSuccessTilt).c_str(), x, piv::kGoalX, piv::kGoalTolerance);
  reason_ = buf;
}

}  // namespace btrl::sim
