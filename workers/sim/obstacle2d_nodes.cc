#include "workers/sim/obstacle2d_nodes.h"

#include "core/bt/leaf_node.h"
#include "core/bt/node_init.h"
#include "workers/sim/obstacle2d_world.h"

namespace btrl::sim {
namespace {

namespace o2d = tasks::obstacle2d;

// The straight-line way-point sequence shared by both motion nodes.
class LinearMotion {
 public:
  // Plans from the robot's current position; returns the number of way-points.
  int Plan(const Obstacle2dWorld& world, o2d::Vec2 target) {
    from_ = world.position();
    to_ = o2d::ClampToWorkspace(target);
    n_ = o2d::WaypointCount(o2d::Norm(to_ - from_));
    k_ = 0;
    return n_;
  }
  // Emits the next way-point, or reports completion on the tick after the last one.
  bt::NodeStatus Advance(Obstacle2dWorld& world) {
    if (k_ == n_) return bt::NodeStatus::kSuccess;
    ++k_;
    if (!world.ExecuteWaypoint(o2d::Waypoint(from_, to_, k_, n_))) return bt::NodeStatus::kFailure;
    return bt::NodeStatus::kRunning;
  }

 private:
  o2d::Vec2 from_, to_;
  int n_ = 0, k_ = 0;
};

class MoveRelative final : public bt::StatefulActionNode {
 public:
  MoveRelative(const bt::NodeInit& init, Obstacle2dWorld& world)
      : world_(world), dx_(init.Input<double>("dx")), dz_(init.Input<double>("dz")) {}
  static bt::PortList ProvidedPorts() {
    return {bt::InputPort<double>("dx", "x offset of the target from the start position [m]"),
            bt::InputPort<double>("dz", "z offset of the target from the start position [m]")};
  }

 protected:
  bt::NodeStatus OnStart() override {
    const o2d::Vec2 p = world_.position();
    if (motion_.Plan(world_, {p.x + dx_.Get(), p.z + dz_.Get()}) == 0) return bt::NodeStatus::kSuccess;
    return motion_.Advance(world_);
  }
  bt::NodeStatus OnRunning() override { return motion_.Advance(world_); }

 private:
  Obstacle2dWorld& world_;
  bt::Input<double> dx_, dz_;
  LinearMotion motion_;
};

class MoveTo final : public bt::StatefulActionNode {
 public:
  MoveTo(const bt::NodeInit& init, Obstacle2dWorld& world)
      : world_(world), goal_(init.Input<std::vector<double>>("goal")) {}
  static bt::PortList ProvidedPorts() {
    return {bt::InputPort<std::vector<double>>("goal", "target \"x;z\" [m]")};
  }

 protected:
  bt::NodeStatus OnStart() override {
    const std::vector<double>& g = goal_.Get();
    if (g.size() != 2) return bt::NodeStatus::kFailure;
    if (motion_.Plan(world_, {g[0], g[1]}) == 0) return bt::NodeStatus::kSuccess;
    return motion_.Advance(world_);
  }
  bt::NodeStatus OnRunning() override { return motion_.Advance(world_); }

 private:
  Obstacle2dWorld& world_;
  bt::Input<std::vector<double>> goal_;
  LinearMotion motion_;
};

// A condition on the world that fails the tree and names the episode's outcome when it is false.
template <bool (Obstacle2dWorld::*kViolated)() const, tasks::Outcome kOutcome>
class WorldCondition final : public bt::ConditionNode {
 public:
  WorldCondition(const bt::NodeInit&, Obstacle2dWorld& world) : world_(world) {}
  static bt::PortList ProvidedPorts() { return {}; }

 protected:
  bt::NodeStatus Check() override {
    if (!(world_.*kViolated)()) return bt::NodeStatus::kSuccess;
    world_.MarkFailure(kOutcome);
    return bt::NodeStatus::kFailure;
  }

 private:
  Obstacle2dWorld& world_;
};

using NotColliding = WorldCondition<&Obstacle2dWorld::colliding, tasks::Outcome::kCollision>;
using NotInForbiddenRegion =
    WorldCondition<&Obstacle2dWorld::in_forbidden_region, tasks::Outcome::kForbidden>;

}  // namespace

Status RegisterObstacle2dNodes(bt::Factory& factory) {
  BTRL_RETURN_IF_ERROR((factory.Register<MoveRelative, Obstacle2dWorld>("MoveRelative")));
  BTRL_RETURN_IF_ERROR((factory.Register<MoveTo, Obstacle2dWorld>("MoveTo")));
  BTRL_RETURN_IF_ERROR((factory.Register<NotColliding, Obstacle2dWorld>("NotColliding")));
  BTRL_RETURN_IF_ERROR((factory.Register<NotInForbiddenRegion, Obstacle2dWorld>("NotInForbiddenRegion")));
  return Status::Ok();
}

}  // namespace btrl::sim
