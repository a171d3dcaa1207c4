#include "workers/robot/dds_bridge.h"

#include <chrono>

#include "idl/dds/robot_bridgePubSubTypes.h"

namespace btrl::robot {

namespace bmsg = btrl::bridge;

std::string BridgeTopic(const std::string& robot_id, const std::string& leaf) {
  return "rt/btrl/robot/" + robot_id + "/" + leaf;
}

Status ValidateRobotId(const std::string& id) {
  if (id.empty() || id.size() > 48) {
    return InvalidArgumentError("robot id '" + id + "' must have 1..48 characters");
  }
  for (char c : id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    if (!ok) {
      return InvalidArgumentError("robot id '" + id + "' may hold only letters, digits and '_' (it names DDS topics), not '" +
                                  std::string(1, c) + "'");
    }
  }
  return Status::Ok();
}

class DdsBridge::Transport final : public BridgeTransport {
 public:
  Transport(std::string robot_id, std::string worker_id) : robot_id_(std::move(robot_id)), worker_id_(std::move(worker_id)) {}

  Status SendCommand(uint64_t sequence, int64_t stamp, const CartesianCommand& c) override {
    bmsg::RobotCommand m;
    m.protocol(bmsg::kRobotBridgeVersion);
    m.robot_id(robot_id_);
    m.worker_id(worker_id_);
    m.sequence_number(sequence);
    m.stamp_micros(stamp);
    m.goal().x(c.goal.x);
    m.goal().z(c.goal.z);
    m.stiffness().x(c.stiffness.x);
    m.stiffness().z(c.stiffness.z);
    if (!command_w.Write(m)) return UnavailableError("could not publish a command to robot '" + robot_id_ + "'");
    return Status::Ok();
  }
  Status SendStop(uint64_t sequence, int64_t stamp, const std::string& reason) override {
    bmsg::RobotStop m;
    m.protocol(bmsg::kRobotBridgeVersion);
    m.robot_id(robot_id_);
    m.worker_id(worker_id_);
    m.sequence_number(sequence);
    m.stamp_micros(stamp);
    m.reason(reason.substr(0, 255));
    if (!stop_w.Write(m)) return UnavailableError("could not publish a stop to robot '" + robot_id_ + "'");
    return Status::Ok();
  }
  Status SendPlacement(uint64_t sequence, double length, double mass, Vec2 finger) override {
    bmsg::BoxPlacement m;
    m.protocol(bmsg::kRobotBridgeVersion);
    m.robot_id(robot_id_);
    m.worker_id(worker_id_);
    m.sequence_number(sequence);
    m.box_length(length);
    m.box_mass(mass);
    m.finger().x(finger.x);
    m.finger().z(finger.z);
    if (!box_w.Write(m)) return UnavailableError("could not publish a box placement to robot '" + robot_id_ + "'");
    return Status::Ok();
  }

  dds::Writer<bmsg::RobotCommand> command_w;
  dds::Writer<bmsg::RobotStop> stop_w;
  dds::Writer<bmsg::BoxPlacement> box_w;

 private:
  std::string robot_id_, worker_id_;
};

StatusOr<std::unique_ptr<DdsBridge>> DdsBridge::Open(const DdsBridgeOptions& o, const Clock& clock) {
  BTRL_RETURN_IF_ERROR(ValidateRobotId(o.robot_id));
  std::unique_ptr<DdsBridge> b(new DdsBridge());
  b->transport_ = std::make_unique<Transport>(o.robot_id, o.worker_id);
  BridgeOptions bo = o.bridge;
  bo.robot_id = o.robot_id;
  b->robot_ = std::make_unique<BridgeRobot>(*b->transport_, clock, bo);
  dds::DdsOptions d = o.dds;
  d.name = "btrl bridge " + o.robot_id;
  d.participant_profile = dds::WithoutSharedMemory(d.participant_profile);
  BTRL_ASSIGN_OR_RETURN(b->dds_, dds::Participant::Create(d));
  dds::Participant& p = *b->dds_;
  const std::string& id = o.robot_id;
  BTRL_ASSIGN_OR_RETURN(b->transport_->command_w,
                        p.MakeWriter<bmsg::RobotCommandPubSubType>(BridgeTopic(id, "command"), "robot_command"));
  BTRL_ASSIGN_OR_RETURN(b->transport_->stop_w,
                        p.MakeWriter<bmsg::RobotStopPubSubType>(BridgeTopic(id, "stop"), "robot_command"));
  BTRL_ASSIGN_OR_RETURN(b->transport_->box_w,
                        p.MakeWriter<bmsg::BoxPlacementPubSubType>(BridgeTopic(id, "box"), "robot_command"));
  DdsBridge* self = b.get();
  BTRL_RETURN_IF_ERROR(p.MakeReader<bmsg::RobotStatePubSubType>(
      BridgeTopic(id, "state"), "robot_state", [self, id](const bmsg::RobotState& m, const auto&) {
        if (m.protocol() != bmsg::kRobotBridgeVersion || m.robot_id().to_string() != id) {
          ++self->rejected_;
          return;
        }
        BridgeState s;
        s.state.position = {m.position().x(), m.position().z()};
        s.state.velocity = {m.velocity().x(), m.velocity().z()};
        s.state.force = {m.force().x(), m.force().z()};
        s.state.stamp_micros = m.stamp_micros();
        s.sequence = m.sequence_number();
        s.command_sequence = m.command_sequence();
        s.command_stamp_micros = m.command_stamp_micros();
        s.stopped = m.stopped();
        self->robot_->OnState(s);
      }));
  BTRL_RETURN_IF_ERROR(p.MakeReader<bmsg::RobotStatusPubSubType>(
      BridgeTopic(id, "status"), "robot_status", [self, id](const bmsg::RobotStatus& m, const auto&) {
        if (m.protocol() != bmsg::kRobotBridgeVersion || m.robot_id().to_string() != id) {
          ++self->rejected_;
          return;
        }
        BridgeStatus s;
        s.incarnation = m.incarnation();
        s.safety = static_cast<BridgeSafety>(static_cast<int>(m.safety()));
        s.safety_reason = m.safety_reason().to_string();
        s.box_length = m.box_length();
        s.box_tilt_known = m.box_tilt_known();
        s.box_tilt = m.box_tilt();
        s.state_rate_hz = m.state_rate_hz();
        s.real_time_factor = m.real_time_factor();
        s.placement_sequence = m.placement_sequence();
        self->robot_->OnStatus(s);
      }));
  b->keep_alive_ = std::thread([self] {
    while (!self->quit_.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      self->robot_->KeepAlive(100000);
    }
  });
  return b;
}

DdsBridge::~DdsBridge() {
  quit_.store(true);
  if (keep_alive_.joinable()) keep_alive_.join();
  dds_.reset();
}

}  // namespace btrl::robot
