#include "core/bt/testing/fake_nodes.h"

#include <sstream>

namespace btrl::bt::testing {

void ScriptHost::Script(const std::string& name, std::vector<NodeStatus> results) {
  scripts_[name] = Script_{std::move(results), 0};
}

NodeStatus ScriptHost::Next(const std::string& name) {
  ++counters_[name].calls;
  auto it = scripts_.find(name);
  if (it == scripts_.end() || it->second.results.empty()) return NodeStatus::kSuccess;
  Script_& s = it->second;
  const NodeStatus r = s.results[std::min(s.next, s.results.size() - 1)];
  ++s.next;
  return r;
}

std::vector<std::string> ScriptHost::TakeLog() {
  std::vector<std::string> out;
  out.swap(log_);
  return out;
}

NodeStatus FakeCondition::Check() {
  host_.log().push_back(name_ + ":check");
  return host_.Next(name_);
}

NodeStatus FakeSyncAction::Run() {
  host_.log().push_back(name_ + ":run");
  ++host_.counters(name_).starts;
  return host_.Next(name_);
}

NodeStatus FakeStatefulAction::OnStart() {
  host_.log().push_back(name_ + ":start");
  ++host_.counters(name_).starts;
  return host_.Next(name_);
}

NodeStatus FakeStatefulAction::OnRunning() {
  host_.log().push_back(name_ + ":running");
  ++host_.counters(name_).runnings;
  return host_.Next(name_);
}

void FakeStatefulAction::OnHalted() {
  host_.log().push_back(name_ + ":halt");
  ++host_.counters(name_).halts;
}

FakeMove::FakeMove(const NodeInit& init, ScriptHost& host)
    : FakeStatefulAction(init, host),
      dx_(init.Input<double>("dx")),
      dz_(init.Input<double>("dz")) {}

PortList FakeMove::ProvidedPorts() {
  return {InputPort<double>("dx", "relative x motion [m]"),
          InputPort<double>("dz", "relative z motion [m]")};
}

NodeStatus FakeMove::OnStart() {
  std::ostringstream line;
  line << name_ << ":start dx=" << dx_.Get() << " dz=" << dz_.Get();
  host_.log().push_back(line.str());
  ++host_.counters(name_).starts;
  return host_.Next(name_);
}

Status RegisterFakes(Factory& factory) {
  BTRL_RETURN_IF_ERROR((factory.Register<FakeCondition, ScriptHost>("Cond")));
  BTRL_RETURN_IF_ERROR((factory.Register<FakeSyncAction, ScriptHost>("Sync")));
  BTRL_RETURN_IF_ERROR((factory.Register<FakeStatefulAction, ScriptHost>("Act")));
  BTRL_RETURN_IF_ERROR((factory.Register<FakeMove, ScriptHost>("Move")));
  return Status::Ok();
}

namespace {

// Runs for one tick, then succeeds.
class OneTickAction : public StatefulActionNode {
 protected:
  NodeStatus OnStart() override { return NodeStatus::kRunning; }
  NodeStatus OnRunning() override { return NodeStatus::kSuccess; }
};

class MoveRelativeDouble : public OneTickAction {
 public:
  explicit MoveRelativeDouble(const NodeInit& init)
      : dx_(init.Input<double>("dx")), dz_(init.Input<double>("dz")) {}
  static PortList ProvidedPorts() {
    return {InputPort<double>("dx", "relative x motion [m]"),
            InputPort<double>("dz", "relative z motion [m]")};
  }

 private:
  Input<double> dx_;
  Input<double> dz_;
};

class MoveToDouble : public OneTickAction {
 public:
  explicit MoveToDouble(const NodeInit& init) : goal_(init.Input<std::vector<double>>("goal")) {}
  static PortList ProvidedPorts() {
    return {InputPort<std::vector<double>>("goal", "x;z [m]")};
  }

 private:
  Input<std::vector<double>> goal_;
};

class MoveAlongXDouble : public OneTickAction {
 public:
  explicit MoveAlongXDouble(const NodeInit& init) : dx_(init.Input<double>("dx")) {}
  static PortList ProvidedPorts() { return {InputPort<double>("dx", "x motion [m]")}; }

 private:
  Input<double> dx_;
};

class MoveToXDouble : public OneTickAction {
 public:
  explicit MoveToXDouble(const NodeInit& init)
      : x_(init.Input<double>("x")), dz_(init.Input<double>("dz")) {}
  static PortList ProvidedPorts() {
    return {InputPort<double>("x", "x goal [m]"), InputPort<double>("dz", "relative z [m]")};
  }

 private:
  Input<double> x_;
  Input<double> dz_;
};

class TrueCondition : public ConditionNode {
 public:
  explicit TrueCondition(const NodeInit&) {}

 protected:
  NodeStatus Check() override { return NodeStatus::kSuccess; }
};

class ForceAboveDouble : public TrueCondition {
 public:
  explicit ForceAboveDouble(const NodeInit& init)
      : TrueCondition(init), threshold_(init.Input<double>("threshold")) {}
  static PortList ProvidedPorts() {
    return {InputPort<double>("threshold", "contact force [N]")};
  }

 private:
  Input<double> threshold_;
};

}  // namespace

Status RegisterTaskDoubles(Factory& factory) {
  BTRL_RETURN_IF_ERROR(factory.Register<MoveRelativeDouble>("MoveRelative"));
  BTRL_RETURN_IF_ERROR(factory.Register<MoveToDouble>("MoveTo"));
  BTRL_RETURN_IF_ERROR(factory.Register<MoveAlongXDouble>("MoveAlongX"));
  BTRL_RETURN_IF_ERROR(factory.Register<MoveToXDouble>("MoveToX"));
  BTRL_RETURN_IF_ERROR(factory.Register<TrueCondition>("NotColliding"));
  BTRL_RETURN_IF_ERROR(factory.Register<TrueCondition>("NotInForbiddenRegion"));
  BTRL_RETURN_IF_ERROR(factory.Register<TrueCondition>("BoxNotDropped"));
  BTRL_RETURN_IF_ERROR(factory.Register<ForceAboveDouble>("ContactForceAbove"));
  return Status::Ok();
}

std::string MainTree(std::string_view body) {
  return "<root BTCPP_format=\"4\">\n<BehaviorTree ID=\"MainTree\">\n" + std::string(body) +
         "\n</BehaviorTree>\n</root>\n";
}

}  // namespace btrl::bt::testing

namespace btrl::bt::testing {

Harness::Harness() {
  const Status fakes = RegisterFakes(factory);
  BTRL_CHECK(fakes.ok()) << fakes;
  const Status doubles = RegisterTaskDoubles(factory);
  BTRL_CHECK(doubles.ok()) << doubles;
}

std::unique_ptr<TreeInstance> Harness::Make(std::string_view body, InstanceOptions options) {
  auto tree = Tree::FromText(MainTree(body), factory);
  BTRL_CHECK(tree.ok()) << tree.status();
  if (options.host == nullptr) options.host = &host;
  if (options.clock == nullptr) options.clock = &clock;
  auto instance = (*tree)->Instantiate(options);
  BTRL_CHECK(instance.ok()) << instance.status();
  return std::move(instance).value();
}

}  // namespace btrl::bt::testing
