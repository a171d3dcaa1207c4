#include "workers/sim/pivoting_nodes.h"

#include <cmath>
#include <cstdio>

#include "core/bt/leaf_node.h"
#include "core/bt/node_init.h"
#include "workers/sim/pivoting_world.h"

namespace btrl::sim {
namespace {

using robot::Vec2;

// The way-point stream shared by the three motions.
class LinearMotion {
 public:
  explicit LinearMotion(PivotingWorld& world) : world_(world) {}

  // Starts towards goal(start) from the measured position.
  template <typename GoalOf>
  bt::NodeStatus Start(GoalOf goal_of) {
    auto s = world_.robot().State();
    if (!s.ok()) return Refused(s.status());
    from_ = s->position;
    to_ = goal_of(from_);
    current_ = from_;
    // A target outside the workspace stops the robot before the first way-point.
    Status g = world_.robot().CheckGoal(to_);
    if (!g.ok()) return Refused(g);
    const double step = world_.options().speed * PivotingWorld::kTickMicros * 1e-6;
    n_ = std::max(1, static_cast<int>(std::ceil(robot::Norm(to_ - from_) / step - 1e-9)));
    k_ = 0;
    settle_ = world_.options().settle_ticks;
    return Advance();
  }

  bt::NodeStatus Advance() {
    auto s = world_.robot().State();
    if (!s.ok()) return Refused(s.status());
    if (k_ < n_) {
      ++k_;
      current_ = k_ == n_ ? to_ : from_ + (static_cast<double>(k_) / n_) * (to_ - from_);
      Status c = world_.robot().Command({.goal = current_});
      if (!c.ok()) return Refused(c);
      return bt::NodeStatus::kRunning;
    }
    if (settle_-- > 0) return bt::NodeStatus::kRunning;
    world_.MotionFinished(from_, to_);
    return bt::NodeStatus::kSuccess;
  }

  // Halted by a parent (AN1 when the contact is detected): hold here.
  void Halt() {
    world_.robot().Stop();
    world_.MotionFinished(from_, current_);
  }

 private:
  bt::NodeStatus Refused(const Status& s) {
    world_.MarkFailure(tasks::Outcome::kSafetyStop, s.message());
    world_.robot().Stop();
    return bt::NodeStatus::kFailure;
  }

  PivotingWorld& world_;
  Vec2 from_, to_, current_;
  int n_ = 0, k_ = 0, settle_ = 0;
};

class MoveAlongX final : public bt::StatefulActionNode {
 public:
  MoveAlongX(const bt::NodeInit& init, PivotingWorld& world)
      : motion_(world), dx_(init.Input<double>("dx")) {}
  static bt::PortList ProvidedPorts() {
    return {bt::InputPort<double>("dx", "x motion from the start [m]")};
  }

 protected:
  bt::NodeStatus OnStart() override {
    return motion_.Start([&](Vec2 p) { return Vec2{p.x + dx_.Get(), p.z}; });
  }
  bt::NodeStatus OnRunning() override { return motion_.Advance(); }
  void OnHalted() override { motion_.Halt(); }

 private:
  LinearMotion motion_;
  bt::Input<double> dx_;
};

class MoveRelative final : public bt::StatefulActionNode {
 public:
  MoveRelative(const bt::NodeInit& init, PivotingWorld& world)
      : motion_(world), dx_(init.Input<double>("dx")), dz_(init.Input<double>("dz")) {}
  static bt::PortList ProvidedPorts() {
    return {bt::InputPort<double>("dx", "relative x motion [m]; learned"),
            bt::InputPort<double>("dz", "relative z motion [m]; learned")};
  }

 protected:
  bt::NodeStatus OnStart() override {
    return motion_.Start([&](Vec2 p) { return Vec2{p.x + dx_.Get(), p.z + dz_.Get()}; });
  }
  bt::NodeStatus OnRunning() override { return motion_.Advance(); }
  void OnHalted() override { motion_.Halt(); }

 private:
  LinearMotion motion_;
  bt::Input<double> dx_, dz_;
};

class MoveToX final : public bt::StatefulActionNode {
 public:
  MoveToX(const bt::NodeInit& init, PivotingWorld& world)
      : motion_(world), x_(init.Input<double>("x")), dz_(init.Input<double>("dz")) {}
  static bt::PortList ProvidedPorts() {
    return {bt::InputPort<double>("x", "x goal [m]"),
            bt::InputPort<double>("dz", "relative z motion [m]; learned")};
  }

 protected:
  bt::NodeStatus OnStart() override {
    return motion_.Start([&](Vec2 p) { return Vec2{x_.Get(), p.z + dz_.Get()}; });
  }
  bt::NodeStatus OnRunning() override { return motion_.Advance(); }
  void OnHalted() override { motion_.Halt(); }

 private:
  LinearMotion motion_;
  bt::Input<double> x_, dz_;
};

class ContactForceAbove final : public bt::ConditionNode {
 public:
  ContactForceAbove(const bt::NodeInit& init, PivotingWorld& world)
      : world_(world), threshold_(init.Input<double>("threshold")) {}
  static bt::PortList ProvidedPorts() {
    return {bt::InputPort<double>("threshold", "contact force [N]")};
  }

 protected:
  bt::NodeStatus Check() override {
    auto s = world_.robot().State();
    if (!s.ok()) {
      world_.MarkFailure(tasks::Outcome::kSafetyStop, s.status().message());
      return bt::NodeStatus::kFailure;
    }
    if (robot::Norm(s->force) <= threshold_.Get()) return bt::NodeStatus::kFailure;
    world_.ContactDetected();
    return bt::NodeStatus::kSuccess;
  }

 private:
  PivotingWorld& world_;
  bt::Input<double> threshold_;
};

class BoxNotDropped final : public bt::ConditionNode {
 public:
  BoxNotDropped(const bt::NodeInit&, PivotingWorld& world) : world_(world) {}
  static bt::PortList ProvidedPorts() { return {}; }

 protected:
  bt::NodeStatus Check() override {
    if (!world_.box_dropped()) return bt::NodeStatus::kSuccess;
    if (world_.operator_saw_drop()) {
      world_.MarkFailure(tasks::Outcome::kFailure, "the box dropped (the operator said so)");
      return bt::NodeStatus::kFailure;
    }
    char buf[128];
    std::snprintf(buf, sizeof(buf), "the box dropped: its tilt fell from %.1f to %.1f deg",
                  world_.max_box_tilt() * 180 / M_PI, world_.box_tilt() * 180 / M_PI);
    world_.MarkFailure(tasks::Outcome::kFailure, buf);
    return bt::NodeStatus::kFailure;
  }

 private:
  PivotingWorld& world_;
};

}  // namespace

Status RegisterPivotingNodes(bt::Factory& factory) {
  BTRL_RETURN_IF_ERROR((factory.Register<MoveAlongX, PivotingWorld>("MoveAlongX")));
  BTRL_RETURN_IF_ERROR((factory.Register<MoveRelative, PivotingWorld>("MoveRelative")));
  BTRL_RETURN_IF_ERROR((factory.Register<MoveToX, PivotingWorld>("MoveToX")));
  BTRL_RETURN_IF_ERROR((factory.Register<ContactForceAbove, PivotingWorld>("ContactForceAbove")));
  BTRL_RETURN_IF_ERROR((factory.Register<BoxNotDropped, PivotingWorld>("BoxNotDropped")));
  return Status::Ok();
}

}  // namespace btrl::sim
