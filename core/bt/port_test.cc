// Specs of ports: text conversion, defaults, typed handles, unset reads, and NodeInit / host misuse.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

#include "core/bt/port.h"
#include "core/bt/testing/fake_nodes.h"
#include "core/bt/tree.h"

namespace btrl::bt {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::MainTree;

TEST(ParsePortValueTest, ConvertsEachSupportedType) {
  EXPECT_EQ(std::get<bool>(*ParsePortValue(PortType::kBool, "true")), true);
  EXPECT_EQ(std::get<bool>(*ParsePortValue(PortType::kBool, " 0 ")), false);
  EXPECT_EQ(std::get<int>(*ParsePortValue(PortType::kInt, "-42")), -42);
  EXPECT_EQ(std::get<int64_t>(*ParsePortValue(PortType::kInt64, "9000000000")), 9000000000);
  EXPECT_DOUBLE_EQ(std::get<double>(*ParsePortValue(PortType::kDouble, "1e-3")), 1e-3);
  EXPECT_EQ(std::get<std::string>(*ParsePortValue(PortType::kString, " as is ")), " as is ");
  EXPECT_THAT(std::get<std::vector<double>>(*ParsePortValue(PortType::kDoubleVector, "1.0; 0.05")),
              ElementsAre(1.0, 0.05));
  EXPECT_TRUE(std::get<std::vector<double>>(*ParsePortValue(PortType::kDoubleVector, "")).empty());
}

TEST(ParsePortValueTest, RejectsIncompleteOrOutOfRangeText) {
  EXPECT_THAT(ParsePortValue(PortType::kBool, "yes").status().message(),
              HasSubstr("expected true or false (bool), got \"yes\""));
  EXPECT_FALSE(ParsePortValue(PortType::kInt, "12abc").ok());
  EXPECT_FALSE(ParsePortValue(PortType::kInt, "").ok());
  EXPECT_THAT(ParsePortValue(PortType::kInt, "99999999999").status().message(),
              HasSubstr("an integer in range"));
  EXPECT_FALSE(ParsePortValue(PortType::kDouble, "1.0.0").ok());
  EXPECT_FALSE(ParsePortValue(PortType::kDouble, "nan").ok());
  EXPECT_THAT(ParsePortValue(PortType::kDoubleVector, "1;;2").status().message(),
              HasSubstr("element \"\" is not a number"));
}

TEST(FormatPortValueTest, RoundTripsThroughParse) {
  for (const PortValue& v : {PortValue(true), PortValue(std::in_place_type<int>, -3),
                             PortValue(0.1), PortValue(std::vector<double>{1.0, 0.05, -2.5e-7}),
                             PortValue(std::string("x y"))}) {
    auto back = ParsePortValue(TypeOf(v), FormatPortValue(v));
    ASSERT_TRUE(back.ok()) << FormatPortValue(v);
    EXPECT_EQ(*back, v) << FormatPortValue(v);
  }
  EXPECT_EQ(FormatPortValue(PortValue(0.1)), "0.1");
}

TEST(ValidatePortListTest, RejectsBadNamesDuplicatesAndMisplacedDefaults) {
  EXPECT_TRUE(ValidatePortList({InputPort<double>("dx"), OutputPort<int>("n")}).ok());
  EXPECT_FALSE(ValidatePortList({InputPort<double>("name")}).ok());
  EXPECT_FALSE(ValidatePortList({InputPort<double>("_x")}).ok());
  EXPECT_FALSE(ValidatePortList({InputPort<double>("dx"), OutputPort<int>("dx")}).ok());
}

// Records what its ports read, in the host.
struct ProbeHost : Host {
  std::vector<std::string> seen;
};

class Probe : public SyncActionNode {
 public:
  Probe(const NodeInit& init, ProbeHost& host)
      : host_(host),
        flag_(init.Input<bool>("flag")),
        count_(init.Input<int>("count")),
        big_(init.Input<int64_t>("big")),
        speed_(init.Input<double>("speed")),
        label_(init.Input<std::string>("label")),
        goal_(init.Input<std::vector<double>>("goal")),
        out_(init.Output<double>("out")) {}

  static PortList ProvidedPorts() {
    return {InputPort<bool>("flag", true, "a flag"),
            InputPort<int>("count", 3, "a count"),
            InputPort<int64_t>("big", int64_t{7}, "a big count"),
            InputPort<double>("speed", 0.1, "default 0.1"),
            InputPort<std::string>("label", std::string("none"), "a label"),
            InputPort<std::vector<double>>("goal", std::vector<double>{1.0, 0.05}, "x;z [m]"),
            OutputPort<double>("out", "speed times count")};
  }

 protected:
  NodeStatus Run() override {
    std::string s = std::to_string(flag_.Get()) + " " + std::to_string(count_.Get()) + " " +
                    std::to_string(big_.Get()) + " " + FormatPortValue(PortValue(speed_.Get())) +
                    " " + label_.Get() + " " + FormatPortValue(PortValue(goal_.Get()));
    host_.seen.push_back(s);
    out_.Set(speed_.Get() * count_.Get());
    return NodeStatus::kSuccess;
  }

 private:
  ProbeHost& host_;
  Input<bool> flag_;
  Input<int> count_;
  Input<int64_t> big_;
  Input<double> speed_;
  Input<std::string> label_;
  Input<std::vector<double>> goal_;
  Output<double> out_;
};

class PortsTest : public ::testing::Test {
 protected:
  PortsTest() { BTRL_CHECK((factory_.Register<Probe, ProbeHost>("Probe").ok())); }

  std::unique_ptr<TreeInstance> Make(std::string_view body) {
    auto tree = Tree::FromText(MainTree(body), factory_, "ports.xml");
    BTRL_CHECK(tree.ok()) << tree.status();
    auto instance = (*tree)->Instantiate({.host = &host_});
    BTRL_CHECK(instance.ok()) << instance.status();
    return std::move(instance).value();
  }

  Factory factory_;
  ProbeHost host_;
};

TEST_F(PortsTest, LiteralsAreConvertedAtLoadTimeAndDefaultsFillTheRest) {
  auto tree = Make(R"(<Sequence>
    <Probe/>
    <Probe flag="false" count="-2" big="12345678901" speed="0.5" label="hi" goal="2;3;4"/>
  </Sequence>)");
  EXPECT_EQ(tree->Tick(), NodeStatus::kSuccess);
  EXPECT_THAT(host_.seen, ElementsAre("1 3 7 0.1 none 1;0.05", "0 -2 12345678901 0.5 hi 2;3;4"));
}

TEST_F(PortsTest, BlackboardInputsReadTheCurrentValueAndOutputsWriteIt) {
  auto tree = Make(R"(<Sequence>
    <Probe speed="{v}" count="{n}" out="{result}"/>
    <Probe speed="{result}" count="1"/>
  </Sequence>)");
  ASSERT_TRUE(tree->blackboard().Set<double>("v", 0.25).ok());
  ASSERT_TRUE(tree->blackboard().Set<int>("n", 4).ok());
  EXPECT_EQ(tree->Tick(), NodeStatus::kSuccess);
  EXPECT_THAT(host_.seen, ElementsAre("1 4 7 0.25 none 1;0.05", "1 1 7 1 none 1;0.05"));
  EXPECT_EQ(*tree->blackboard().Get<double>("result"), 1.0);
  // Later values are seen by the same handles.
  ASSERT_TRUE(tree->blackboard().Set<double>("v", 2.0).ok());
  EXPECT_EQ(tree->Tick(), NodeStatus::kSuccess);
  EXPECT_EQ(*tree->blackboard().Get<double>("result"), 8.0);
  EXPECT_TRUE(tree->error().ok());
}

TEST_F(PortsTest, ReadingAnUnsetEntryFailsTheNodeAndRecordsWhere) {
  auto tree = Make("<Fallback>\n<Probe speed=\"{v}\"/>\n<AlwaysSuccess/>\n</Fallback>");
  // The node fails, the Fallback moves on: the tick goes on with the usual semantics.
  EXPECT_EQ(tree->Tick(), NodeStatus::kSuccess);
  EXPECT_EQ(tree->error().code(), StatusCode::kFailedPrecondition);
  EXPECT_THAT(tree->error().message(),
              HasSubstr("ports.xml:4: node Probe (MainTree/Fallback/Probe): input port 'speed' "
                        "reads blackboard entry {v}, which is not set"));
}

// Asks for ports it did not declare, or with the wrong type.
class Confused : public SyncActionNode {
 public:
  Confused(const NodeInit& init, ProbeHost&) {
    if (init.name() == "undeclared") (void)init.Input<double>("nope");
    if (init.name() == "wrong_type") (void)init.Input<int>("dx");
    if (init.name() == "wrong_direction") (void)init.Output<double>("dx");
    if (init.name() == "throws") throw std::runtime_error("no robot");
  }
  static PortList ProvidedPorts() { return {InputPort<double>("dx", 0.0, "")}; }

 protected:
  NodeStatus Run() override { return NodeStatus::kSuccess; }
};

TEST_F(PortsTest, NodeInitMisuseAndThrowingConstructorsFailInstantiation) {
  ASSERT_TRUE((factory_.Register<Confused, ProbeHost>("Confused").ok()));
  const std::pair<const char*, const char*> cases[] = {
      {"undeclared", "asks for port 'nope' which it does not declare"},
      {"wrong_type", "asks for port 'dx' as int, but declares it double"},
      {"wrong_direction", "asks for port 'dx' to write, but it is an input port"},
      {"throws", "threw: no robot"}};
  for (const auto& [name, reason] : cases) {
    auto tree = Tree::FromText(MainTree("<Confused name=\"" + std::string(name) + "\"/>"),
                               factory_, "ports.xml");
    ASSERT_TRUE(tree.ok()) << tree.status();
    auto instance = (*tree)->Instantiate({.host = &host_});
    ASSERT_FALSE(instance.ok()) << name;
    EXPECT_THAT(instance.status().message(), HasSubstr("ports.xml:3: "));
    EXPECT_THAT(instance.status().message(), HasSubstr(reason));
  }
}

struct OtherHost : Host {};

TEST_F(PortsTest, HostOfTheWrongTypeOrNoHostFailsInstantiation) {
  auto tree = Tree::FromText(MainTree("<Probe/>"), factory_, "ports.xml");
  ASSERT_TRUE(tree.ok());
  auto none = (*tree)->Instantiate({});
  ASSERT_FALSE(none.ok());
  EXPECT_THAT(none.status().message(),
              HasSubstr("node Probe (MainTree/Probe) needs a host of type btrl::bt::(anonymous "
                        "namespace)::ProbeHost, but the instance has no host"));
  OtherHost other;
  auto wrong = (*tree)->Instantiate({.host = &other});
  ASSERT_FALSE(wrong.ok());
  EXPECT_THAT(wrong.status().message(), HasSubstr("host is a btrl::bt::(anonymous namespace)::OtherHost"));
}

}  // namespace
}  // namespace btrl::bt
