// DdsBridge: the worker's end of the robot bridge over DDS (idl/dds/robot_bridge.idl,
// docs/robot-bridge.md): a BridgeRobot fed by the robot's state and status topics, sending
// commands, stops and box placements on the robot's command topics. It owns its DDS participant,
// so the topic callbacks stop before the BridgeRobot goes away.
//
// Also the topic names of the protocol, shared with the robot's side (workers/sim/robot_sim.h).
//
// Thread safety: robot() is thread-safe (BridgeRobot's contract); Open and destruction from one
// thread.
#pragma once

#include <atomic>
#include <memory>
#include <thread>
#include <string>

#include "core/common/clock.h"
#include "services/common/dds.h"
#include "workers/robot/bridge_robot.h"

namespace btrl::robot {

// "rt/btrl/robot/<robot_id>/<leaf>", leaf one of state, command, stop, status, box.
std::string BridgeTopic(const std::string& robot_id, const std::string& leaf);
// A robot id is 1..48 characters of [A-Za-z0-9_] (it is part of topic names).
Status ValidateRobotId(const std::string& robot_id);

struct DdsBridgeOptions {
  dds::DdsOptions dds;
  std::string robot_id;       // required
  std::string worker_id;      // who commands, sent with every command
  BridgeOptions bridge;       // bridge.robot_id is set from robot_id
};

class DdsBridge {
 public:
  // Creates the participant and the endpoints and starts a thread that repeats the command in
  // force every 100 ms (BridgeRobot::KeepAlive); does not wait for the robot (robot().alive()).
  static StatusOr<std::unique_ptr<DdsBridge>> Open(const DdsBridgeOptions& options, const Clock& clock);
  ~DdsBridge();
  DdsBridge(const DdsBridge&) = delete;
  DdsBridge& operator=(const DdsBridge&) = delete;

  BridgeRobot& robot() { return *robot_; }
  // Samples of another protocol version or robot id, dropped.
  uint64_t rejected() const { return rejected_.load(); }

 private:
  class Transport;
  DdsBridge() = default;

  std::atomic<bool> quit_{false};
  std::thread keep_alive_;  // BridgeRobot::KeepAlive every 50 ms
  std::unique_ptr<Transport> transport_;
  std::unique_ptr<BridgeRobot> robot_;
  std::unique_ptr<dds::Participant> dds_;  // last member: destroyed first
  std::atomic<uint64_t> rejected_{0};
};

}  // namespace btrl::robot
