// The tick path does not allocate: a tree using every node kind, blackboard and learnable ports,
// a ParameterSource and an ActionObserver is ticked while global operator new counts calls.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "core/bt/action_observer.h"
#include "core/bt/parameter_source.h"
#include "core/bt/tree.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace btrl::bt {
namespace {

// Cycles through RUNNING, SUCCESS, FAILURE by a counter, reading its ports.
class Cycler : public StatefulActionNode {
 public:
  explicit Cycler(const NodeInit& init)
      : gain_(init.Input<double>("gain")), out_(init.Output<double>("out")) {}
  static PortList ProvidedPorts() {
    return {InputPort<double>("gain", 1.0, "scale"), OutputPort<double>("out", "last value")};
  }

 protected:
  NodeStatus OnStart() override { return Next(); }
  NodeStatus OnRunning() override { return Next(); }

 private:
  NodeStatus Next() {
    out_.Set(gain_.Get() * static_cast<double>(++n_));
    switch (n_ % 3) {
      case 0: return NodeStatus::kRunning;
      case 1: return NodeStatus::kSuccess;
      default: return NodeStatus::kFailure;
    }
  }
  Input<double> gain_;
  Output<double> out_;
  long n_ = 0;
};

class Flip : public ConditionNode {
 public:
  explicit Flip(const NodeInit& init) : in_(init.Input<double>("in")) {}
  static PortList ProvidedPorts() { return {InputPort<double>("in", 0.0, "value")}; }

 protected:
  NodeStatus Check() override {
    return (++n_ + static_cast<long>(in_.Get())) % 4 == 0 ? NodeStatus::kFailure
                                                          : NodeStatus::kSuccess;
  }

 private:
  Input<double> in_;
  long n_ = 0;
};

class Fixed : public ParameterSource {
 public:
  Status SelectParameters(const ParameterizedAction&, std::span<double> theta) override {
    for (double& t : theta) t = 0.25;
    return Status::Ok();
  }
};

class Counting : public ActionObserver {
 public:
  void OnActionStart(const ActionInfo&, std::span<const double>) override { ++starts; }
  void OnActionEnd(const ActionInfo&, NodeStatus, bool) override { ++ends; }
  long starts = 0;
  long ends = 0;
};

constexpr char kEveryNode[] = R"xml(<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <KeepRunningUntilFailure><ForceSuccess>
      <Parallel success_count="-1" failure_count="-1">
        <ForceSuccess><ReactiveSequence>
          <Flip in="{v}"/>
          <Sequence><Cycler gain="learn(0.0, 1.0)" out="{v}"/><AlwaysSuccess/></Sequence>
        </ReactiveSequence></ForceSuccess>
        <ForceSuccess><ReactiveFallback>
          <Flip/><SequenceWithMemory><Cycler/><Cycler/></SequenceWithMemory>
        </ReactiveFallback></ForceSuccess>
        <Fallback><Inverter><Cycler/></Inverter><ForceFailure><AlwaysFailure/></ForceFailure></Fallback>
        <ForceSuccess><RetryUntilSuccessful num_attempts="3"><Cycler/></RetryUntilSuccessful></ForceSuccess>
        <ForceSuccess><Repeat num_cycles="{cycles}"><Cycler/></Repeat></ForceSuccess>
        <ForceSuccess><Timeout msec="30"><Delay delay_msec="10"><Cycler/></Delay></Timeout></ForceSuccess>
        <ForceSuccess><SubTree ID="Sub" value="{v}"/></ForceSuccess>
      </Parallel>
    </ForceSuccess></KeepRunningUntilFailure>
  </BehaviorTree>
  <BehaviorTree ID="Sub"><Sequence><Flip in="{value}"/><Cycler out="{value}"/></Sequence></BehaviorTree>
</root>)xml";

TEST(TickAllocationTest, TickingAndHaltingDoNotAllocate) {
  Factory f;
  ASSERT_TRUE(f.Register<Cycler>("Cycler").ok());
  ASSERT_TRUE(f.Register<Flip>("Flip").ok());
  auto tree = Tree::FromText(kEveryNode, f);
  ASSERT_TRUE(tree.ok()) << tree.status();
  Fixed params;
  Counting observer;
  ManualClock clock;
  auto instance = (*tree)->Instantiate({.params = &params, .observer = &observer, .clock = &clock});
  ASSERT_TRUE(instance.ok()) << instance.status();
  TreeInstance& t = **instance;
  ASSERT_TRUE(t.blackboard().Set<int>("cycles", 2).ok());
  ASSERT_TRUE(t.blackboard().Set<double>("v", 0.0).ok());

  const long before = g_allocations.load();
  for (int i = 0; i < 5000; ++i) {
    t.Tick();
    clock.AdvanceMicros(7000);
    if (i % 97 == 0) t.Halt();
  }
  const long allocations = g_allocations.load() - before;
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(t.error().ok()) << t.error();
  EXPECT_GT(observer.starts, 1000);
  EXPECT_GT(observer.ends, 1000);
}

}  // namespace
}  // namespace btrl::bt
