#include "core/bt/testing/extension_fakes.h"

#include <vector>

#include "core/bt/parent_node.h"

namespace btrl::bt {

StatusOr<testing::Pose> PortConverter<testing::Pose>::FromString(std::string_view text) {
  const size_t comma = text.find(',');
  if (comma == std::string_view::npos) {
    return InvalidArgumentError("expected x,y (Pose), got \"" + std::string(text) + "\"");
  }
  BTRL_ASSIGN_OR_RETURN(PortValue x, ParsePortValue(PortType::kDouble, text.substr(0, comma)));
  BTRL_ASSIGN_OR_RETURN(PortValue y, ParsePortValue(PortType::kDouble, text.substr(comma + 1)));
  return testing::Pose{std::get<double>(x), std::get<double>(y)};
}

std::string PortConverter<testing::Pose>::ToString(const testing::Pose& p) {
  return FormatPortValue(PortValue(p.x)) + "," + FormatPortValue(PortValue(p.y));
}

namespace testing {
namespace {

class TurnTaker : public ControlNode {
 public:
  explicit TurnTaker(const NodeInit&) {}

 protected:
  NodeStatus Tick() override {
    const NodeStatus s = TickChild(next_);
    if (s == NodeStatus::kRunning) return s;
    next_ = (next_ + 1) % child_count();
    if (s == NodeStatus::kFailure || next_ == 0) HaltChildren();
    return s == NodeStatus::kFailure ? s : (next_ == 0 ? NodeStatus::kSuccess : NodeStatus::kRunning);
  }
  void OnHalted() override { next_ = 0; }

 private:
  int next_ = 0;
};

class Twice : public DecoratorNode {
 public:
  explicit Twice(const NodeInit&) {}

 protected:
  NodeStatus Tick() override {
    if (status() == NodeStatus::kIdle) count_ = 0;
    const NodeStatus s = TickChild();
    if (s != NodeStatus::kSuccess) return s;
    HaltChild();
    return ++count_ >= 2 ? NodeStatus::kSuccess : NodeStatus::kRunning;
  }

 private:
  int count_ = 0;
};

class GoToPose : public SyncActionNode {
 public:
  explicit GoToPose(const NodeInit& init)
      : goal_(init.Input<Pose>("goal")),
        waypoints_(init.Input<std::vector<Pose>>("waypoints")),
        mode_(init.Input<Mode>("mode")),
        reached_(init.Output<Pose>("reached")) {}
  static PortList ProvidedPorts() {
    return {InputPort<Pose>("goal", "x,y"),
            InputPort<std::vector<Pose>>("waypoints", std::vector<Pose>{}, "x,y;x,y"),
            InputPort<Mode>("mode", Mode::kFast, "FAST or SLOW"), OutputPort<Pose>("reached")};
  }

 protected:
  NodeStatus Run() override {
    // Ends at the last way-point, else at the goal.
    const std::vector<Pose>& w = waypoints_.Get();
    reached_.Set(w.empty() ? goal_.Get() : w.back());
    return mode_.Get() == Mode::kSlow ? NodeStatus::kFailure : NodeStatus::kSuccess;
  }

 private:
  Input<Pose> goal_;
  Input<std::vector<Pose>> waypoints_;
  Input<Mode> mode_;
  Output<Pose> reached_;
};

}  // namespace

Status RegisterExtensionFakes(Factory& factory) {
  BTRL_RETURN_IF_ERROR(factory.Register<TurnTaker>("TurnTaker"));
  BTRL_RETURN_IF_ERROR(factory.Register<Twice>("Twice"));
  BTRL_RETURN_IF_ERROR(factory.Register<GoToPose>("GoToPose"));
  BTRL_RETURN_IF_ERROR(
      factory.RegisterScriptingEnums<Mode>({{"FAST", Mode::kFast}, {"SLOW", Mode::kSlow}}));
  return Status::Ok();
}

}  // namespace testing
}  // namespace btrl::bt
