// BridgeRobot: a robot::Robot on the far side of a robot bridge (idl/dds/robot_bridge.idl,
// docs/robot-bridge.md) — states arrive as messages, commands and stops leave as messages. No
// transport here: a BridgeTransport sends, and whoever receives (the DDS adapter in
// workers/robot/dds_bridge.h, or a test) calls OnState / OnStatus. Used under a SafeRobot, which
// adds the workspace, speed and force limits; BridgeRobot itself owns what only a bridge can get
// wrong: silence and stale states.
//
// Time: a state's age is judged by when it *arrived* on `clock` (robot and worker clocks are not
// synchronised); State() reports stamp_micros = that arrival time, so a SafeRobot on the same
// clock measures the same age. The robot's own stamp is kept in robot_stamp_micros().
//
// Fails: State() is Unavailable when no state has arrived yet, or when the newest one is older than
// BridgeOptions::max_state_age_micros ("the robot bridge is silent: the last state of robot 'r1'
// arrived 212.3 ms ago, the limit is 50.0 ms"). Command() is Unavailable on a silent bridge (and
// then sends a stop instead: a robot that comes back must not resume an old motion).
//
// Thread safety: every method may be called from any thread (one mutex): the receive side runs on
// the transport's thread, the tree on its own. The clock must be thread-safe (SteadyClock) when
// both sides run.
#pragma once

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/common/clock.h"
#include "workers/robot/robot.h"

namespace btrl::robot {

// One RobotState message, without transport.
struct BridgeState {
  RobotState state;                  // stamp_micros: the robot's clock
  uint64_t sequence = 0;
  uint64_t command_sequence = 0;     // the last command the robot applied (0: none)
  int64_t command_stamp_micros = 0;  // its stamp, echoed (our clock)
  bool stopped = false;
};

enum class BridgeSafety { kOk = 0, kStopped = 1, kFault = 2 };

// One RobotStatus message (the robot's 10 Hz heartbeat), without transport.
struct BridgeStatus {
  uint64_t incarnation = 0;
  BridgeSafety safety = BridgeSafety::kOk;
  std::string safety_reason;
  double box_length = 0;             // [m]; 0 unknown
  bool box_tilt_known = false;
  double box_tilt = 0;               // [rad]
  double state_rate_hz = 0;
  double real_time_factor = 0;
  uint64_t placement_sequence = 0;
};

// What BridgeRobot sends. Implementations must not call back into the BridgeRobot.
class BridgeTransport {
 public:
  virtual ~BridgeTransport() = default;
  virtual Status SendCommand(uint64_t sequence, int64_t stamp_micros, const CartesianCommand& c) = 0;
  virtual Status SendStop(uint64_t sequence, int64_t stamp_micros, const std::string& reason) = 0;
  virtual Status SendPlacement(uint64_t sequence, double box_length, double box_mass, Vec2 finger) = 0;
};

struct BridgeOptions {
  std::string robot_id = "robot";          // for messages only
  int64_t max_state_age_micros = 50000;    // State() refuses an older state [us]
  int64_t max_status_age_micros = 1000000; // status() is empty past this [us]
  size_t max_latencies = 1 << 20;          // round-trip samples kept for TakeLatencies()
};

class BridgeRobot final : public Robot {
 public:
  // transport and clock must outlive this.
  BridgeRobot(BridgeTransport& transport, const Clock& clock, BridgeOptions options = {});

  // Receive side. A state with a sequence not above the newest one is dropped (reordered or
  // repeated) unless it is a driver restart: sequence 1, or any sequence once the newest state is
  // older than max_state_age_micros (the restarted driver's first samples may be lost).
  void OnState(const BridgeState& s);
  void OnStatus(const BridgeStatus& s);

  // robot::Robot.
  StatusOr<RobotState> State() override;
  Status Command(const CartesianCommand& command) override;
  void Stop() override { StopBecause("stop"); }
  void StopBecause(const std::string& reason);

  // Age of the newest state on the clock [us]; -1 if none ever arrived.
  int64_t state_age_micros() const;
  // The newest state is younger than max_state_age_micros.
  bool alive() const;
  // The newest status, if younger than max_status_age_micros.
  std::optional<BridgeStatus> status() const;
  // The robot's own stamp of the newest state.
  int64_t robot_stamp_micros() const;
  uint64_t states_received() const;
  uint64_t states_dropped() const;  // out of order or repeated

  // Asks the robot to set up a box (a simulated robot rebuilds its scene); returns the placement's
  // sequence, echoed by status()->placement_sequence once done. Sequences start at a random value
  // per BridgeRobot and increase by 1, so they are unique across workers.
  StatusOr<uint64_t> PlaceBox(double box_length, double box_mass, Vec2 finger);

  // Sends the last command again (with a new sequence) if one is in force — none since the last
  // stop — and it went out more than `older_than_micros` ago, so the robot's command timeout only
  // fires when this process is gone, not while a motion waits at its goal or for the policy.
  void KeepAlive(int64_t older_than_micros);

  // Round trips seen since the last call [us]: a command sent -> the first state echoing it.
  std::vector<int64_t> TakeLatencies();

  const BridgeOptions& options() const { return options_; }

 private:
  Status SilentLocked(int64_t now) const;

  BridgeTransport& transport_;
  const Clock& clock_;
  BridgeOptions options_;
  mutable std::mutex mu_;
  std::optional<BridgeState> last_;
  int64_t last_arrival_ = 0;
  std::optional<BridgeStatus> status_;
  int64_t status_arrival_ = 0;
  uint64_t next_sequence_ = 1;
  uint64_t last_echoed_ = 0;
  uint64_t placement_sequence_ = 0;
  std::optional<CartesianCommand> in_force_;
  int64_t sent_at_ = 0;
  uint64_t received_ = 0, dropped_ = 0;
  std::vector<int64_t> latencies_;
};

}  // namespace btrl::robot
