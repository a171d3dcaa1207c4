// bt_bench: ticks per second of a 10-node reactive tree in which every node is ticked on every
// tick, of a tree with a Script and two scripted pre-conditions, and the cost of parsing and of
// instantiating a tree per episode. Not a test; run it pinned
// to one core, e.g. `taskset -c 0 build/core/bt/bt_bench`.
//
//   ReactiveSequence
//     Above value={x} min=0.5        condition, reads a blackboard entry and a literal
//     Above value={x} min=0.0
//     Inverter
//       Above value={x} min=2.0      fails, so the Inverter succeeds
//     ReactiveSequence
//       Above value={x} min=0.1
//       Above value={x} min=0.2
//       Step                          sync action, succeeds
//       Hold                          stateful action, keeps running
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "core/bt/tree.h"

namespace btrl::bt {
namespace {

class Above : public ConditionNode {
 public:
  explicit Above(const NodeInit& init)
      : value_(init.Input<double>("value")), min_(init.Input<double>("min")) {}
  static PortList ProvidedPorts() {
    return {InputPort<double>("value", "value to test"), InputPort<double>("min", "lower bound")};
  }

 protected:
  NodeStatus Check() override {
    return value_.Get() >= min_.Get() ? NodeStatus::kSuccess : NodeStatus::kFailure;
  }

 private:
  Input<double> value_;
  Input<double> min_;
};

class Step : public SyncActionNode {
 public:
  explicit Step(const NodeInit&) {}
  long steps = 0;

 protected:
  NodeStatus Run() override {
    ++steps;
    return NodeStatus::kSuccess;
  }
};

class Hold : public StatefulActionNode {
 public:
  explicit Hold(const NodeInit&) {}

 protected:
  NodeStatus OnStart() override { return NodeStatus::kRunning; }
  NodeStatus OnRunning() override { return NodeStatus::kRunning; }
};

class MoveRelative : public StatefulActionNode {
 public:
  explicit MoveRelative(const NodeInit& init)
      : dx_(init.Input<double>("dx")), dz_(init.Input<double>("dz")) {}
  static PortList ProvidedPorts() {
    return {InputPort<double>("dx", "relative x [m]"), InputPort<double>("dz", "relative z [m]")};
  }

 protected:
  NodeStatus OnStart() override { return NodeStatus::kRunning; }
  NodeStatus OnRunning() override { return NodeStatus::kSuccess; }

 private:
  Input<double> dx_;
  Input<double> dz_;
};

class MoveTo : public StatefulActionNode {
 public:
  explicit MoveTo(const NodeInit& init) : goal_(init.Input<std::vector<double>>("goal")) {}
  static PortList ProvidedPorts() { return {InputPort<std::vector<double>>("goal", "x;z [m]")}; }

 protected:
  NodeStatus OnStart() override { return NodeStatus::kRunning; }
  NodeStatus OnRunning() override { return NodeStatus::kSuccess; }

 private:
  Input<std::vector<double>> goal_;
};

constexpr char kReactive10[] = R"(<root BTCPP_format="4">
  <BehaviorTree ID="Bench">
    <ReactiveSequence>
      <Above value="{x}" min="0.5"/>
      <Above value="{x}" min="0.0"/>
      <Inverter><Above value="{x}" min="2.0"/></Inverter>
      <ReactiveSequence>
        <Above value="{x}" min="0.1"/>
        <Above value="{x}" min="0.2"/>
        <Step/>
        <Hold/>
      </ReactiveSequence>
    </ReactiveSequence>
  </BehaviorTree>
</root>)";

constexpr char kObstacleK3[] = R"xml(<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <ReactiveSequence>
      <Above value="{x}" min="0.0"/>
      <Sequence>
        <MoveRelative dx="learn(-0.5, 0.5)" dz="learn(-0.5, 0.5)"/>
        <MoveRelative dx="learn(-0.5, 0.5)" dz="learn(-0.5, 0.5)"/>
        <MoveRelative dx="learn(-0.5, 0.5)" dz="learn(-0.5, 0.5)"/>
        <MoveTo goal="1.0;0.05"/>
      </Sequence>
    </ReactiveSequence>
  </BehaviorTree>
</root>)xml";

// Every node ticked every tick: a Script, a condition with _skipIf, an action with _failureIf.
constexpr char kScripted[] = R"xml(<root BTCPP_format="4">
  <BehaviorTree ID="Scripted">
    <ReactiveSequence>
      <Script code="y := x * 2 + 1"/>
      <Above value="{x}" min="0.5" _skipIf="x &lt; 0"/>
      <Step _failureIf="y &gt; 100 &amp;&amp; x &lt; 0"/>
      <Hold/>
    </ReactiveSequence>
  </BehaviorTree>
</root>)xml";

using Clock = std::chrono::steady_clock;

// Thread CPU time: on a shared machine wall time also counts the time other processes ran.
double CpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

void Die(const Status& s) {
  std::fprintf(stderr, "bt_bench: %s\n", s.ToString().c_str());
  std::exit(1);
}

int Main() {
  Factory f;
  for (const Status& s : {f.Register<Above>("Above"), f.Register<Step>("Step"),
                          f.Register<Hold>("Hold"), f.Register<MoveRelative>("MoveRelative"),
                          f.Register<MoveTo>("MoveTo")}) {
    if (!s.ok()) Die(s);
  }
  auto tree = Tree::FromText(kReactive10, f, "reactive10");
  if (!tree.ok()) Die(tree.status());
  auto instance = (*tree)->Instantiate();
  if (!instance.ok()) Die(instance.status());
  TreeInstance& bench = **instance;
  if (Status s = bench.blackboard().Set<double>("x", 1.0); !s.ok()) Die(s);

  // Ticks per second: best and median of 7 rounds.
  // BTRL_BENCH_TICKS: ticks per round (default 10 M); set, the bench stops after this part
  // (for instruction counts under valgrind).
  const char* ticks_env = std::getenv("BTRL_BENCH_TICKS");
  const long kTicks = ticks_env != nullptr ? std::atol(ticks_env) : 10'000'000;
  std::vector<double> rates;
  std::vector<double> cpu_rates;
  for (int round = 0; round < 7; ++round) {
    const auto t0 = Clock::now();
    const double c0 = CpuSeconds();
    for (long i = 0; i < kTicks; ++i) {
      if (bench.Tick() != NodeStatus::kRunning) Die(InternalError("tree stopped running"));
    }
    cpu_rates.push_back(kTicks / (CpuSeconds() - c0));
    rates.push_back(kTicks / Seconds(t0, Clock::now()));
  }
  std::sort(rates.begin(), rates.end());
  std::sort(cpu_rates.begin(), cpu_rates.end());
  std::printf("reactive 10-node tree (%d nodes, all ticked every tick):\n",
              (*tree)->node_count());
  std::printf("  ticks/s: median %.2f M, best %.2f M  (%.1f ns/tick, %.2f ns per node)\n",
              rates[3] / 1e6, rates.back() / 1e6, 1e9 / rates[3], 1e9 / rates[3] / 10);
  std::printf("  ticks per CPU second: median %.2f M, best %.2f M\n", cpu_rates[3] / 1e6,
              cpu_rates.back() / 1e6);
  if (ticks_env != nullptr) return 0;

  {
    auto scripted = Tree::FromText(kScripted, f, "scripted");
    if (!scripted.ok()) Die(scripted.status());
    auto inst = (*scripted)->Instantiate();
    if (!inst.ok()) Die(inst.status());
    if (Status s = (*inst)->blackboard().Set<double>("x", 1.0); !s.ok()) Die(s);
    constexpr long kScriptTicks = 2'000'000;
    std::vector<double> srates;
    for (int round = 0; round < 5; ++round) {
      const auto t0 = Clock::now();
      for (long i = 0; i < kScriptTicks; ++i) {
        if ((*inst)->Tick() != NodeStatus::kRunning) Die((*inst)->error());
      }
      srates.push_back(kScriptTicks / Seconds(t0, Clock::now()));
    }
    std::sort(srates.begin(), srates.end());
    std::printf("scripted tree (Script + _skipIf + _failureIf, %d nodes): ticks/s: median %.2f M, "
                "best %.2f M  (%.1f ns/tick)\n",
                (*scripted)->node_count(), srates[2] / 1e6, srates.back() / 1e6, 1e9 / srates[2]);
  }

  // Parsing and instantiation per episode.
  for (const auto& [name, xml] : {std::pair{"reactive10", kReactive10},
                                  std::pair{"obstacle2d_k3", kObstacleK3},
                                  std::pair{"scripted", kScripted}}) {
    constexpr int kParses = 2000;
    const auto p0 = Clock::now();
    std::shared_ptr<const Tree> parsed;
    for (int i = 0; i < kParses; ++i) {
      auto t = Tree::FromText(xml, f, name);
      if (!t.ok()) Die(t.status());
      parsed = *t;
    }
    const double parse_us = Seconds(p0, Clock::now()) / kParses * 1e6;
    constexpr int kEpisodes = 200000;
    const auto i0 = Clock::now();
    for (int i = 0; i < kEpisodes; ++i) {
      auto episode = parsed->Instantiate();
      if (!episode.ok()) Die(episode.status());
    }
    const double instantiate_us = Seconds(i0, Clock::now()) / kEpisodes * 1e6;
    std::printf("%s: parse %.1f us per tree, instantiate %.2f us per episode (%d nodes)\n", name,
                parse_us, instantiate_us, parsed->node_count());
  }
  return 0;
}

}  // namespace
}  // namespace btrl::bt

int main() { return btrl::bt::Main(); }
