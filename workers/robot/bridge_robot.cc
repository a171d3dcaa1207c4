#include "workers/robot/bridge_robot.h"

#include <cstdio>
#include <random>

namespace btrl::robot {

BridgeRobot::BridgeRobot(BridgeTransport& transport, const Clock& clock, BridgeOptions options)
    : transport_(transport), clock_(clock), options_(std::move(options)) {
  // Placements count from a random start, so a robot's echo of another (earlier) worker's
  // placement never passes for this one's.
  std::random_device rd;
  placement_sequence_ = ((static_cast<uint64_t>(rd()) << 32) | rd()) >> 8;
}

void BridgeRobot::OnState(const BridgeState& s) {
  const int64_t now = clock_.NowMicros();
  std::lock_guard<std::mutex> lock(mu_);
  ++received_;
  // Best-effort delivery may reorder; only a driver restart goes backwards: its sequence 1, or
  // (that sample lost) any sample after the old stream has gone silent.
  const bool restart = s.sequence == 1 || now - last_arrival_ > options_.max_state_age_micros;
  if (last_.has_value() && s.sequence <= last_->sequence && !restart) {
    ++dropped_;
    return;
  }
  last_ = s;
  last_arrival_ = now;
  if (s.command_sequence > last_echoed_) {
    last_echoed_ = s.command_sequence;
    if (latencies_.size() < options_.max_latencies && s.command_stamp_micros > 0) {
      latencies_.push_back(now - s.command_stamp_micros);
    }
  }
}

void BridgeRobot::OnStatus(const BridgeStatus& s) {
  const int64_t now = clock_.NowMicros();
  std::lock_guard<std::mutex> lock(mu_);
  status_ = s;
  status_arrival_ = now;
}

Status BridgeRobot::SilentLocked(int64_t now) const {
  if (!last_.has_value()) {
    return UnavailableError("the robot bridge is silent: no state from robot '" + options_.robot_id + "' yet");
  }
  const int64_t age = now - last_arrival_;
  if (age <= options_.max_state_age_micros) return Status::Ok();
  char buf[256];
  std::snprintf(buf, sizeof(buf),
                "the robot bridge is silent: the last state of robot '%s' arrived %.1f ms ago, the "
                "limit is %.1f ms",
                options_.robot_id.c_str(), age / 1e3, options_.max_state_age_micros / 1e3);
  return UnavailableError(buf);
}

StatusOr<RobotState> BridgeRobot::State() {
  const int64_t now = clock_.NowMicros();
  std::lock_guard<std::mutex> lock(mu_);
  BTRL_RETURN_IF_ERROR(SilentLocked(now));
  RobotState s = last_->state;
  s.stamp_micros = last_arrival_;
  return s;
}

Status BridgeRobot::Command(const CartesianCommand& command) {
  const int64_t now = clock_.NowMicros();
  uint64_t seq = 0;
  {
    std::lock_guard<std::mutex> lock(mu_);
    Status silent = SilentLocked(now);
    seq = next_sequence_++;
    if (!silent.ok()) {
      // Never leave a command behind that a returning robot could act on.
      in_force_.reset();
      (void)transport_.SendStop(seq, now, silent.message());
      return silent;
    }
    in_force_ = command;
    sent_at_ = now;
  }
  return transport_.SendCommand(seq, now, command);
}

void BridgeRobot::StopBecause(const std::string& reason) {
  const int64_t now = clock_.NowMicros();
  uint64_t seq = 0;
  {
    std::lock_guard<std::mutex> lock(mu_);
    seq = next_sequence_++;
    in_force_.reset();
  }
  (void)transport_.SendStop(seq, now, reason);  // never fails (Robot::Stop); the robot's own
                                                // command timeout covers a lost link
}

int64_t BridgeRobot::state_age_micros() const {
  const int64_t now = clock_.NowMicros();
  std::lock_guard<std::mutex> lock(mu_);
  return last_.has_value() ? now - last_arrival_ : -1;
}

bool BridgeRobot::alive() const {
  const int64_t now = clock_.NowMicros();
  std::lock_guard<std::mutex> lock(mu_);
  return SilentLocked(now).ok();
}

std::optional<BridgeStatus> BridgeRobot::status() const {
  const int64_t now = clock_.NowMicros();
  std::lock_guard<std::mutex> lock(mu_);
  if (!status_.has_value() || now - status_arrival_ > options_.max_status_age_micros) return std::nullopt;
  return status_;
}

int64_t BridgeRobot::robot_stamp_micros() const {
  std::lock_guard<std::mutex> lock(mu_);
  return last_.has_value() ? last_->state.stamp_micros : 0;
}

uint64_t BridgeRobot::states_received() const {
  std::lock_guard<std::mutex> lock(mu_);
  return received_;
}

uint64_t BridgeRobot::states_dropped() const {
  std::lock_guard<std::mutex> lock(mu_);
  return dropped_;
}

StatusOr<uint64_t> BridgeRobot::PlaceBox(double box_length, double box_mass, Vec2 finger) {
  uint64_t seq = 0;
  {
    std::lock_guard<std::mutex> lock(mu_);
    seq = ++placement_sequence_;
  }
  BTRL_RETURN_IF_ERROR(transport_.SendPlacement(seq, box_length, box_mass, finger));
  return seq;
}

void BridgeRobot::KeepAlive(int64_t older_than_micros) {
  const int64_t now = clock_.NowMicros();
  CartesianCommand c;
  uint64_t seq = 0;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!in_force_.has_value() || now - sent_at_ <= older_than_micros) return;
    if (!SilentLocked(now).ok()) return;  // the next Command() turns into a stop
    c = *in_force_;
    seq = next_sequence_++;
    sent_at_ = now;
  }
  (void)transport_.SendCommand(seq, now, c);
}

std::vector<int64_t> BridgeRobot::TakeLatencies() {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<int64_t> out;
  out.swap(latencies_);
  return out;
}

}  // namespace btrl::robot
