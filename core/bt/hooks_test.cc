// Specs of the ParameterSource and ActionObserver hooks and of the ParameterSpace numbering.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <limits>
#include <sstream>

#include "core/bt/action_observer.h"
#include "core/bt/parameter_source.h"
#include "core/bt/testing/fake_nodes.h"
#include "core/bt/tree.h"

namespace btrl::bt {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::F;
using testing::Harness;
using testing::R;
using testing::S;

// Hands out queued vectors (the last one repeats) and logs "select <index> <path>".
class QueueSource : public ParameterSource {
 public:
  explicit QueueSource(std::vector<std::string>* log) : log_(log) {}

  // The first Push replaces the default (all zeros).
  void Push(std::vector<double> theta) {
    if (!pushed_) queue_.clear();
    pushed_ = true;
    queue_.push_back(std::move(theta));
  }
  void FailWith(Status s) { fail_ = std::move(s); }

  Status SelectParameters(const ParameterizedAction& an, std::span<double> theta) override {
    log_->push_back("select " + std::to_string(an.index) + " " + an.path);
    if (!fail_.ok()) return fail_;
    const std::vector<double>& v = queue_.front();
    for (size_t k = 0; k < theta.size() && k < v.size(); ++k) theta[k] = v[k];
    if (queue_.size() > 1) queue_.pop_front();
    return Status::Ok();
  }

 private:
  std::vector<std::string>* log_;
  std::deque<std::vector<double>> queue_{{0.0, 0.0}};
  bool pushed_ = false;
  Status fail_;
};

// Logs "begin <id>#<an_index> [theta...]" and "end <id>#<an_index> <RESULT>[ halted]".
class LogObserver : public ActionObserver {
 public:
  explicit LogObserver(std::vector<std::string>* log) : log_(log) {}

  void OnActionStart(const ActionInfo& a, std::span<const double> theta) override {
    std::ostringstream s;
    s << "begin " << a.node_name << "#" << a.an_index;
    for (double v : theta) s << " " << v;
    if ((a.action != nullptr) != (a.an_index > 0)) s << " INCONSISTENT";
    log_->push_back(s.str());
  }
  void OnActionEnd(const ActionInfo& a, NodeStatus result, bool halted) override {
    log_->push_back("end " + a.node_name + "#" + std::to_string(a.an_index) + " " +
                    NodeStatusName(result) + (halted ? " halted" : ""));
  }

 private:
  std::vector<std::string>* log_;
};

class HooksTest : public ::testing::Test {
 protected:
  std::unique_ptr<TreeInstance> Make(std::string_view body) {
    return h_.Make(body, {.params = &source_, .observer = &observer_});
  }

  Harness h_;
  QueueSource source_{&h_.host.log()};
  LogObserver observer_{&h_.host.log()};
};

TEST_F(HooksTest, SelectsBeforeTheObserverAndTheNodeAndEndsAfterIt) {
  h_.host.Script("A", {R, S});
  auto tree = Make(R"xml(<Sequence>
    <Move name="A" dx="learn(-0.5, 0.5)" dz="learn(-0.5, 0.5)"/>
    <Act name="B"/>
  </Sequence>)xml");
  source_.Push({0.25, -0.125});
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_THAT(h_.host.TakeLog(), ElementsAre("select 1 MainTree/Sequence/A", "begin A#1 0.25 -0.125",
                                             "A:start dx=0.25 dz=-0.125"));
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h_.host.TakeLog(), ElementsAre("A:running", "end A#1 SUCCESS", "begin B#0",
                                             "B:start", "end B#0 SUCCESS"));
  EXPECT_TRUE(tree->error().ok());
}

TEST_F(HooksTest, ClipsEachComponentToItsBounds) {
  auto tree = Make(R"xml(<Move name="A" dx="learn(-0.5, 0.5)" dz="learn(0.0, 0.2)"/>)xml");
  source_.Push({5.0, -1.0});
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h_.host.TakeLog(), ElementsAre("select 1 MainTree/A", "begin A#1 0.5 0",
                                             "A:start dx=0.5 dz=0", "end A#1 SUCCESS"));
}

TEST_F(HooksTest, SelectsAgainOnEachStartButNotWhileRunning) {
  h_.host.Script("A", {R, R, S, R});
  auto tree = Make(R"xml(<Move name="A" dx="learn(-1, 1)" dz="0"/>)xml");
  source_.Push({0.1});
  source_.Push({0.2});
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_EQ(tree->Tick(), R);
  std::vector<std::string> selects;
  for (const std::string& line : h_.host.TakeLog()) {
    if (line.rfind("A:start", 0) == 0) selects.push_back(line);
  }
  EXPECT_THAT(selects, ElementsAre("A:start dx=0.1 dz=0", "A:start dx=0.2 dz=0"));
}

TEST_F(HooksTest, NanParameterFailsTheTickNamesTheComponentAndStopsTheTree) {
  h_.host.Script("C", {S, S});
  h_.host.Script("B", {R});
  auto tree = Make(R"xml(<ReactiveSequence>
    <Cond name="C"/>
    <Parallel success_count="2">
      <Act name="B"/>
      <Move name="A" dx="learn(-1, 1)" dz="learn(-1, 1)"/>
      <Act name="never"/>
    </Parallel>
  </ReactiveSequence>)xml");
  source_.Push({0.0, std::numeric_limits<double>::quiet_NaN()});
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_EQ(tree->status(), F);
  EXPECT_EQ(tree->error().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(tree->error().message(),
              HasSubstr(":7: node Move 'A' (MainTree/ReactiveSequence/Parallel/A): parameterized "
                        "action 1: component 1 'dz' is NaN"));
  // A never ran, the node after it was not ticked, and the running B was halted.
  EXPECT_THAT(h_.host.TakeLog(),
              ElementsAre("C:check", "begin B#0", "B:start", "select 1 MainTree/ReactiveSequence/Parallel/A",
                          "B:halt", "end B#0 IDLE halted"));
  // Later ticks do nothing.
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_TRUE(h_.host.TakeLog().empty());
}

TEST_F(HooksTest, InfiniteParameterAndSourceErrorsAreFatalToo) {
  {
    auto tree = Make(R"xml(<Move name="A" dx="learn(-1, 1)" dz="0"/>)xml");
    source_.Push({std::numeric_limits<double>::infinity()});
    EXPECT_EQ(tree->Tick(), F);
    EXPECT_THAT(tree->error().message(), HasSubstr("component 0 'dx' is infinite"));
  }
  {
    auto tree = Make(R"xml(<Move name="A" dx="learn(-1, 1)" dz="0"/>)xml");
    source_.FailWith(UnavailableError("policy not loaded"));
    EXPECT_EQ(tree->Tick(), F);
    EXPECT_EQ(tree->error().code(), StatusCode::kUnavailable);
    EXPECT_THAT(tree->error().message(),
                HasSubstr("parameterized action 1: the parameter source failed: policy not loaded"));
    EXPECT_EQ(h_.host.counters("A").starts, 0);
  }
}

// Writes only the first component.
class LazySource : public ParameterSource {
 public:
  Status SelectParameters(const ParameterizedAction&, std::span<double> theta) override {
    theta[0] = 0.0;
    return Status::Ok();
  }
};

TEST_F(HooksTest, ComponentsTheSourceLeavesUnwrittenAreCaughtAsNan) {
  LazySource lazy;
  auto tree = h_.Make(R"xml(<Move name="A" dx="learn(-1, 1)" dz="learn(-1, 1)"/>)xml", {.params = &lazy});
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_THAT(tree->error().message(), HasSubstr("component 1 'dz' is NaN"));
}

TEST_F(HooksTest, ParameterizedActionWithoutASourceIsAnError) {
  auto tree = h_.Make(R"xml(<Move name="A" dx="learn(-1, 1)" dz="0"/>)xml");
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_EQ(tree->error().code(), StatusCode::kFailedPrecondition);
  EXPECT_THAT(tree->error().message(), HasSubstr("has no ParameterSource"));
}

TEST_F(HooksTest, ObserverHearsHaltsOfRunningActions) {
  h_.host.Script("C", {S, F});
  h_.host.Script("A", {R});
  auto tree = Make(R"xml(<ReactiveSequence><Cond name="C"/><Act name="A"/></ReactiveSequence>)xml");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_THAT(h_.host.TakeLog(), ElementsAre("C:check", "begin A#0", "A:start", "C:check",
                                             "A:halt", "end A#0 IDLE halted"));
  // Halt() on an idle tree reports nothing.
  tree->Halt();
  EXPECT_TRUE(h_.host.TakeLog().empty());
}

TEST_F(HooksTest, ObserverHearsBuiltInActionsButNotConditions) {
  auto tree = Make(R"xml(<Sequence><Cond name="C"/><AlwaysSuccess name="ok"/></Sequence>)xml");
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h_.host.TakeLog(), ElementsAre("C:check", "begin ok#0", "end ok#0 SUCCESS"));
}

constexpr char kNumbered[] = R"xml(<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Move name="first" dx="learn(-0.5, 0.5)" dz="learn(-0.5, 0.5)"/>
      <SubTree ID="Approach"/>
      <Move dx="0.0" dz="learn(0.0, 0.2)"/>
      <SubTree ID="Approach" name="again"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Approach">
    <Sequence>
      <Move dx="learn(-0.1, 0.1)" dz="0"/>
      <Move dx="0" dz="0"/>
    </Sequence>
  </BehaviorTree>
</root>)xml";

TEST_F(HooksTest, NumbersParameterizedActionsInPreOrderAcrossSubTrees) {
  auto tree = Tree::FromText(kNumbered, h_.factory);
  ASSERT_TRUE(tree.ok()) << tree.status();
  const ParameterSpace& space = (*tree)->parameter_space();
  ASSERT_EQ(space.size(), 4);
  EXPECT_EQ(space.max_components(), 2);
  EXPECT_EQ(space.total_components(), 5);
  EXPECT_THAT(space.ComponentNames(), ElementsAre("1.dx", "1.dz", "2.dx", "3.dz", "4.dx"));
  std::vector<std::string> paths;
  for (const ParameterizedAction& a : space.actions()) paths.push_back(a.path);
  EXPECT_THAT(paths, ElementsAre("MainTree/Sequence/first",
                                 "MainTree/Sequence/Approach/Sequence/Move[1]",
                                 "MainTree/Sequence/Move", "MainTree/Sequence/again/Sequence/Move[1]"));
  EXPECT_EQ(space.actions()[1].line, 12);
  EXPECT_EQ(space.actions()[2].components[0].lo, 0.0);
  EXPECT_EQ(space.actions()[2].components[0].hi, 0.2);
  EXPECT_EQ(space.offset(3), 3);
  EXPECT_EQ(space.Find(5), nullptr);

  // At run time the source is asked for 1, 2, 3, 4 in that order.
  auto instance = (*tree)->Instantiate({.host = &h_.host, .params = &source_});
  ASSERT_TRUE(instance.ok());
  EXPECT_EQ((*instance)->Tick(), S);
  std::vector<std::string> selects;
  for (const std::string& line : h_.host.TakeLog()) {
    if (line.rfind("select", 0) == 0) selects.push_back(line.substr(0, 8));
  }
  EXPECT_THAT(selects, ElementsAre("select 1", "select 2", "select 3", "select 4"));
}

// learn(lo, hi) works on actions under every v4 control node and decorator, with scripted pre- and
// post-conditions on them, under script-driven nodes, and inside SubTrees: each action is a
// ParameterizedAction, asked for its theta when it starts.
TEST_F(HooksTest, LearnableActionsWorkUnderEveryV4NodeWithConditionsAndInSubTrees) {
  auto tree = Tree::FromText(R"xml(<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Script code="go := true; mode := 'a'"/>
      <AsyncSequence><Move name="m1" dx="learn(0, 1)" dz="0" _post="moved := 1"/></AsyncSequence>
      <ParallelAll><Move name="m2" dx="learn(0, 1)" dz="0"/></ParallelAll>
      <IfThenElse><ScriptCondition code="go"/><Move name="m3" dx="learn(0, 1)" dz="0"/></IfThenElse>
      <TryCatch><Move name="m4" dx="learn(0, 1)" dz="0"/><AlwaysSuccess/></TryCatch>
      <Switch2 variable="{mode}" case_1="a" case_2="b">
        <Move name="m5" dx="learn(0, 1)" dz="0"/><AlwaysFailure/><AlwaysFailure/>
      </Switch2>
      <RunOnce><Move name="m6" dx="learn(0, 1)" dz="0"/></RunOnce>
      <Precondition if="go &amp;&amp; moved == 1" else="FAILURE"><Move name="m7" dx="learn(0, 1)" dz="0"/></Precondition>
      <LoopDouble queue="0.5" value="{v}"><Move name="m8" dx="learn(0, 1)" dz="{v}"/></LoopDouble>
      <Move name="skipped" dx="learn(0, 1)" dz="0" _skipIf="go"/>
      <SubTree ID="Guarded" name="guarded"/>
      <Move name="m10" dx="learn(0, 1)" dz="0" _failureIf="!go" _onSuccess="done := true"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Guarded">
    <ReactiveSequence><ScriptCondition code="true"/><Move name="m9" dx="learn(0, 1)" dz="0"/></ReactiveSequence>
  </BehaviorTree>
</root>)xml", h_.factory);
  ASSERT_TRUE(tree.ok()) << tree.status();
  ASSERT_EQ((*tree)->parameter_space().size(), 11);
  for (int k = 1; k <= 11; ++k) source_.Push({k / 100.0});
  auto inst = (*tree)->Instantiate({.host = &h_.host, .params = &source_});
  ASSERT_TRUE(inst.ok()) << inst.status();
  NodeStatus s = R;
  for (int i = 0; i < 20 && s == R; ++i) s = (*inst)->Tick();
  EXPECT_EQ(s, S) << (*inst)->error();
  std::vector<std::string> starts;
  for (const std::string& line : h_.host.TakeLog()) {
    if (line.find(":start") != std::string::npos) starts.push_back(line);
  }
  // The skipped action is never asked (so it takes no theta); the others get theirs in order.
  EXPECT_THAT(starts, ElementsAre("m1:start dx=0.01 dz=0", "m2:start dx=0.02 dz=0",
                                  "m3:start dx=0.03 dz=0", "m4:start dx=0.04 dz=0",
                                  "m5:start dx=0.05 dz=0", "m6:start dx=0.06 dz=0",
                                  "m7:start dx=0.07 dz=0", "m8:start dx=0.08 dz=0.5",
                                  "m9:start dx=0.09 dz=0", "m10:start dx=0.1 dz=0"));
  EXPECT_EQ(*(*inst)->blackboard().TryGet<bool>("done"), true);
}

}  // namespace
}  // namespace btrl::bt
