// Test doubles for BT engine tests: leaves whose results are scripted per node name through a
// ScriptHost, which also counts and logs what the engine did to them (checks, starts, OnRunning
// calls, halts); stand-ins for the task nodes the deploy/trees XML files use; and small helpers to
// build trees from XML snippets. Test-only (library btrl_bt_testing).
//
// Thread safety: none; one test, one thread.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/bt/factory.h"
#include "core/bt/host.h"
#include "core/bt/leaf_node.h"
#include "core/bt/node_init.h"
#include "core/bt/tree.h"
#include "core/common/clock.h"

namespace btrl::bt::testing {

inline constexpr NodeStatus S = NodeStatus::kSuccess;
inline constexpr NodeStatus F = NodeStatus::kFailure;
inline constexpr NodeStatus R = NodeStatus::kRunning;

// Scripts and records the fake leaves, by their XML `name`.
class ScriptHost : public Host {
 public:
  struct Counters {
    int calls = 0;     // Check / Run / OnStart / OnRunning calls
    int starts = 0;    // Run or OnStart (a sync action starts each time it runs)
    int runnings = 0;  // OnRunning
    int halts = 0;     // OnHalted
  };

  // The results node `name` returns, one per call; the last one repeats. Unscripted: SUCCESS.
  void Script(const std::string& name, std::vector<NodeStatus> results);
  NodeStatus Next(const std::string& name);

  Counters& counters(const std::string& name) { return counters_[name]; }
  // "A:check", "A:run", "A:start", "A:running", "A:halt" in call order.
  std::vector<std::string>& log() { return log_; }
  // The log since the last call, then cleared.
  std::vector<std::string> TakeLog();

 private:
  struct Script_ {
    std::vector<NodeStatus> results;
    size_t next = 0;
  };
  std::map<std::string, Script_> scripts_;
  std::map<std::string, Counters> counters_;
  std::vector<std::string> log_;
};

// "Cond": Check() returns the script.
class FakeCondition : public ConditionNode {
 public:
  FakeCondition(const NodeInit& init, ScriptHost& host) : name_(init.name()), host_(host) {}

 protected:
  NodeStatus Check() override;

 private:
  std::string name_;
  ScriptHost& host_;
};

// "Sync": Run() returns the script.
class FakeSyncAction : public SyncActionNode {
 public:
  FakeSyncAction(const NodeInit& init, ScriptHost& host) : name_(init.name()), host_(host) {}

 protected:
  NodeStatus Run() override;

 private:
  std::string name_;
  ScriptHost& host_;
};

// "Act": OnStart() and OnRunning() return the script; OnHalted() is counted.
class FakeStatefulAction : public StatefulActionNode {
 public:
  FakeStatefulAction(const NodeInit& init, ScriptHost& host) : name_(init.name()), host_(host) {}

 protected:
  NodeStatus OnStart() override;
  NodeStatus OnRunning() override;
  void OnHalted() override;

  std::string name_;
  ScriptHost& host_;
};

// "Move" (dx, dz: double inputs): a stateful action that logs "A:start dx=<dx> dz=<dz>" and then
// follows its script like "Act".
class FakeMove : public FakeStatefulAction {
 public:
  FakeMove(const NodeInit& init, ScriptHost& host);
  static PortList ProvidedPorts();

 protected:
  NodeStatus OnStart() override;

 private:
  Input<double> dx_;
  Input<double> dz_;
};

// Registers Cond, Sync, Act and Move (all needing a ScriptHost).
Status RegisterFakes(Factory& factory);

// Registers hostless stand-ins for the task nodes of deploy/trees with their real IDs and ports:
// actions MoveRelative(dx, dz), MoveTo(goal: vector<double>), MoveAlongX(dx), MoveToX(x, dz) that
// run for one tick and succeed; conditions NotColliding, NotInForbiddenRegion, BoxNotDropped,
// ContactForceAbove(threshold) that succeed.
Status RegisterTaskDoubles(Factory& factory);

// A factory with the fakes and the task doubles, a ScriptHost and a ManualClock; Make() loads a
// MainTree snippet and instantiates it with them, dying with the error if either step fails (a bug
// in the test).
struct Harness {
  Harness();
  std::unique_ptr<TreeInstance> Make(std::string_view body, InstanceOptions options = {});

  Factory factory;
  ScriptHost host;
  ManualClock clock;
};

// `<root BTCPP_format="4"><BehaviorTree ID="MainTree">` + body + `</BehaviorTree></root>`.
std::string MainTree(std::string_view body);

}  // namespace btrl::bt::testing
