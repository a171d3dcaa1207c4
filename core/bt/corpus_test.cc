// Runs the corpus of BT.CPP-tutorial-style trees in tests/data/bt_corpus: each file opens with a
// comment stating its documented result,
//
//   <!-- btrl-expect
//   ticks: 3                 the root is RUNNING for ticks - 1 ticks, then finishes
//   status: SUCCESS
//   say: hello|world         what SaySomething / PrintTarget / the gripper actions print, in order
//   bb: key=value            a root blackboard entry after the last tick (one line per entry)
//   -->
//
// and is loaded with the tutorials' node types (SaySomething, ThinkWhatToSay, CalculateGoal,
// PrintTarget, MoveBase, ...), ticked with a ManualClock that advances 100 ms after every tick, and
// with the root entry `ticks` set to the number of the tick about to run.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/bt/factory.h"
#include "core/bt/tree.h"

namespace btrl::bt {
namespace {

class Transcript : public Host {
 public:
  std::vector<std::string> said;
};

class SaySomething : public SyncActionNode {
 public:
  SaySomething(const NodeInit& init, Transcript& t) : msg_(init.Input<std::string>("message")), t_(t) {}
  static PortList ProvidedPorts() { return {InputPort<std::string>("message", "what to say")}; }

 protected:
  NodeStatus Run() override {
    t_.said.push_back(msg_.Get());
    return NodeStatus::kSuccess;
  }

 private:
  Input<std::string> msg_;
  Transcript& t_;
};

class ThinkWhatToSay : public SyncActionNode {
 public:
  explicit ThinkWhatToSay(const NodeInit& init) : text_(init.Output<std::string>("text")) {}
  static PortList ProvidedPorts() { return {OutputPort<std::string>("text", "the answer")}; }

 protected:
  NodeStatus Run() override {
    text_.Set("The answer is 42");
    return NodeStatus::kSuccess;
  }

 private:
  Output<std::string> text_;
};

class CalculateGoal : public SyncActionNode {
 public:
  explicit CalculateGoal(const NodeInit& init) : goal_(init.Output<std::vector<double>>("goal")) {}
  static PortList ProvidedPorts() { return {OutputPort<std::vector<double>>("goal", "x;y")}; }

 protected:
  NodeStatus Run() override {
    goal_.Set({1.1, 2.3});
    return NodeStatus::kSuccess;
  }

 private:
  Output<std::vector<double>> goal_;
};

class PrintTarget : public SyncActionNode {
 public:
  PrintTarget(const NodeInit& init, Transcript& t)
      : target_(init.Input<std::vector<double>>("target")), t_(t) {}
  static PortList ProvidedPorts() { return {InputPort<std::vector<double>>("target", "x;y")}; }

 protected:
  NodeStatus Run() override {
    t_.said.push_back(FormatPortValue(PortValue(target_.Get())));
    return NodeStatus::kSuccess;
  }

 private:
  Input<std::vector<double>> target_;
  Transcript& t_;
};

// RUNNING for `ticks` ticks after it starts, then SUCCESS.
class LongAction : public StatefulActionNode {
 public:
  explicit LongAction(const NodeInit& init) : ticks_(init.Input<int>("ticks")) {}
  static PortList ProvidedPorts() { return {InputPort<int>("ticks", 3, "running ticks")}; }

 protected:
  NodeStatus OnStart() override {
    left_ = ticks_.Get();
    return left_ > 0 ? NodeStatus::kRunning : NodeStatus::kSuccess;
  }
  NodeStatus OnRunning() override { return --left_ > 0 ? NodeStatus::kRunning : NodeStatus::kSuccess; }

 private:
  Input<int> ticks_;
  int left_ = 0;
};

// MoveBase(goal): two RUNNING ticks, then SUCCESS.
class MoveBase : public StatefulActionNode {
 public:
  explicit MoveBase(const NodeInit& init) : goal_(init.Input<std::vector<double>>("goal")) {}
  static PortList ProvidedPorts() { return {InputPort<std::vector<double>>("goal", "x;y;theta")}; }

 protected:
  NodeStatus OnStart() override {
    left_ = 2;
    return goal_.Get().empty() ? NodeStatus::kFailure : NodeStatus::kRunning;
  }
  NodeStatus OnRunning() override { return --left_ > 0 ? NodeStatus::kRunning : NodeStatus::kSuccess; }

 private:
  Input<std::vector<double>> goal_;
  int left_ = 0;
};

template <int kWord>
class Gripper : public SyncActionNode {
 public:
  Gripper(const NodeInit&, Transcript& t) : t_(t) {}

 protected:
  NodeStatus Run() override {
    static const char* kWords[] = {"open", "approach", "close"};
    t_.said.push_back(kWords[kWord]);
    return NodeStatus::kSuccess;
  }

 private:
  Transcript& t_;
};

class Ok : public ConditionNode {
 public:
  explicit Ok(const NodeInit&) {}

 protected:
  NodeStatus Check() override { return NodeStatus::kSuccess; }
};

class IsTrue : public ConditionNode {
 public:
  explicit IsTrue(const NodeInit& init) : v_(init.Input<bool>("value")) {}
  static PortList ProvidedPorts() { return {InputPort<bool>("value", "the answer")}; }

 protected:
  NodeStatus Check() override { return v_.Get() ? NodeStatus::kSuccess : NodeStatus::kFailure; }

 private:
  Input<bool> v_;
};

Factory CorpusFactory() {
  Factory f;
  BTRL_CHECK((f.Register<SaySomething, Transcript>("SaySomething").ok()));
  BTRL_CHECK(f.Register<ThinkWhatToSay>("ThinkWhatToSay").ok());
  BTRL_CHECK(f.Register<CalculateGoal>("CalculateGoal").ok());
  BTRL_CHECK((f.Register<PrintTarget, Transcript>("PrintTarget").ok()));
  BTRL_CHECK(f.Register<LongAction>("LongAction").ok());
  BTRL_CHECK(f.Register<MoveBase>("MoveBase").ok());
  BTRL_CHECK((f.Register<Gripper<0>, Transcript>("OpenGripper").ok()));
  BTRL_CHECK((f.Register<Gripper<1>, Transcript>("ApproachObject").ok()));
  BTRL_CHECK((f.Register<Gripper<2>, Transcript>("CloseGripper").ok()));
  BTRL_CHECK(f.Register<Ok>("CheckBattery").ok());
  BTRL_CHECK(f.Register<Ok>("BatteryOK").ok());
  BTRL_CHECK(f.Register<IsTrue>("IsTrue").ok());
  BTRL_CHECK(f.RegisterScriptingEnum("THE_ANSWER", 42).ok());
  BTRL_CHECK(f.RegisterScriptingEnum("RED", 0).ok());
  BTRL_CHECK(f.RegisterScriptingEnum("YELLOW", 1).ok());
  BTRL_CHECK(f.RegisterScriptingEnum("GREEN", 2).ok());
  BTRL_CHECK(f.RegisterScriptingEnum("BLUE", 3).ok());
  return f;
}

struct Expectation {
  int ticks = 0;
  std::string status;
  std::vector<std::string> said;
  std::vector<std::pair<std::string, std::string>> bb;
};

std::vector<std::string> Split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, sep)) out.push_back(item);
  return out;
}

bool ReadExpectation(const std::string& text, Expectation* e) {
  const size_t begin = text.find("<!-- btrl-expect");
  if (begin == std::string::npos) return false;
  const size_t end = text.find("-->", begin);
  std::stringstream block(text.substr(begin, end - begin));
  std::string line;
  while (std::getline(block, line)) {
    const size_t colon = line.find(": ");
    if (colon == std::string::npos) continue;
    const std::string key = line.substr(0, colon);
    const std::string value = line.substr(colon + 2);
    if (key == "ticks") e->ticks = std::stoi(value);
    if (key == "status") e->status = value;
    if (key == "say") e->said = Split(value, '|');
    if (key == "bb") {
      const size_t eq = value.find('=');
      e->bb.emplace_back(value.substr(0, eq), value.substr(eq + 1));
    }
  }
  return e->ticks > 0 && !e->status.empty();
}

std::string EntryText(const Blackboard& bb, const std::string& key) {
  const auto type = bb.EntryType(key);
  if (!type) return "<no entry>";
  if (!bb.IsSet(key)) return "<unset>";
  switch (*type) {
    case PortType::kBool: return *bb.TryGet<bool>(key) ? "true" : "false";
    case PortType::kInt: return std::to_string(*bb.TryGet<int>(key));
    case PortType::kInt64: return std::to_string(*bb.TryGet<int64_t>(key));
    case PortType::kDouble: return FormatPortValue(PortValue(*bb.TryGet<double>(key)));
    case PortType::kString: return *bb.TryGet<std::string>(key);
    case PortType::kDoubleVector: return FormatPortValue(PortValue(*bb.TryGet<std::vector<double>>(key)));
  }
  return "?";
}

std::string CorpusDir() {
  const char* env = std::getenv("BTRL_SOURCE_DIR");
  const std::string root = env != nullptr ? env : BTRL_SOURCE_DIR_DEFAULT;
  return root + "/tests/data/bt_corpus";
}

TEST(CorpusTest, EveryTreeLoadsTicksAndGivesItsDocumentedResult) {
  const Factory factory = CorpusFactory();
  int checked = 0;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(CorpusDir())) {
    if (entry.path().extension() == ".xml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const auto& path : files) {
    SCOPED_TRACE(path.filename().string());
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    Expectation want;
    ASSERT_TRUE(ReadExpectation(text.str(), &want)) << "no btrl-expect comment";
    auto tree = Tree::FromFile(path.string(), factory);
    ASSERT_TRUE(tree.ok()) << tree.status();
    Transcript transcript;
    ManualClock clock;
    auto inst = (*tree)->Instantiate({.host = &transcript, .clock = &clock});
    ASSERT_TRUE(inst.ok()) << inst.status();
    NodeStatus s = NodeStatus::kRunning;
    int ticks = 0;
    while (s == NodeStatus::kRunning && ticks < 100) {
      ++ticks;
      ASSERT_TRUE((*inst)->blackboard().Set<double>("ticks", ticks).ok());
      s = (*inst)->Tick();
      clock.AdvanceMicros(100'000);
    }
    EXPECT_TRUE((*inst)->error().ok()) << (*inst)->error();
    EXPECT_EQ(NodeStatusName(s), want.status);
    EXPECT_EQ(ticks, want.ticks);
    EXPECT_EQ(transcript.said, want.said);
    for (const auto& [key, value] : want.bb) {
      EXPECT_EQ(EntryText((*inst)->blackboard(), key), value) << "entry " << key;
    }
    ++checked;
  }
  EXPECT_GE(checked, 60) << "the corpus holds at least 60 trees";
}

}  // namespace
}  // namespace btrl::bt
