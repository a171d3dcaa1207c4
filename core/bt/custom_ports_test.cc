// Specs of custom port types (BT.CPP's convertFromString specialisation), enum ports with
// registered scripting enums, Switch cases by enum name, and vector ports of any convertible
// element type in the ';'-separated form.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>

#include "core/bt/factory.h"
#include "core/bt/testing/fake_nodes.h"
#include "core/bt/tree.h"

namespace btrl::bt {

struct Pose2D {
  double x = 0;
  double y = 0;
};

enum class Color { kRed, kGreen, kBlue };

// "x,y", as BT.CPP's tutorial Position2D converter.
template <>
struct PortConverter<Pose2D> {
  static StatusOr<Pose2D> FromString(std::string_view text) {
    const size_t comma = text.find(',');
    Pose2D p;
    if (comma == std::string_view::npos) {
      return InvalidArgumentError("expected x,y (Pose2D), got \"" + std::string(text) + "\"");
    }
    auto x = ParsePortValue(PortType::kDouble, text.substr(0, comma));
    auto y = ParsePortValue(PortType::kDouble, text.substr(comma + 1));
    if (!x.ok() || !y.ok()) {
      return InvalidArgumentError("expected x,y (Pose2D), got \"" + std::string(text) + "\"");
    }
    p.x = std::get<double>(*x);
    p.y = std::get<double>(*y);
    return p;
  }
  static std::string ToString(const Pose2D& p) {
    return FormatPortValue(PortValue(p.x)) + "," + FormatPortValue(PortValue(p.y));
  }
};

namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::F;
using testing::Harness;
using testing::S;

// Reads a Pose2D and reports its coordinates; optionally passes it on.
class GoTo : public SyncActionNode {
 public:
  explicit GoTo(const NodeInit& init)
      : goal_(init.Input<Pose2D>("goal")), x_(init.Output<double>("x")),
        y_(init.Output<double>("y")), echo_(init.Output<Pose2D>("echo")) {}
  static PortList ProvidedPorts() {
    return {InputPort<Pose2D>("goal", Pose2D{1, 2}, "where to go"), OutputPort<double>("x"),
            OutputPort<double>("y"), OutputPort<Pose2D>("echo")};
  }

 protected:
  NodeStatus Run() override {
    const Pose2D& g = goal_.Get();
    x_.Set(g.x);
    y_.Set(g.y);
    echo_.Set(Pose2D{g.x + 1, g.y + 1});
    return NodeStatus::kSuccess;
  }

 private:
  Input<Pose2D> goal_;
  Output<double> x_, y_;
  Output<Pose2D> echo_;
};

class Paint : public SyncActionNode {
 public:
  explicit Paint(const NodeInit& init)
      : color_(init.Input<Color>("color")), out_(init.Output<int>("as_int")) {}
  static PortList ProvidedPorts() { return {InputPort<Color>("color"), OutputPort<int>("as_int")}; }

 protected:
  NodeStatus Run() override {
    out_.Set(static_cast<int>(color_.Get()));
    return NodeStatus::kSuccess;
  }

 private:
  Input<Color> color_;
  Output<int> out_;
};

// Vector ports: reports sizes and a joined rendering.
class Lists : public SyncActionNode {
 public:
  explicit Lists(const NodeInit& init)
      : ids_(init.Input<std::vector<int>>("ids")),
        names_(init.Input<std::vector<std::string>>("names")),
        poses_(init.Input<std::vector<Pose2D>>("poses")),
        summary_(init.Output<std::string>("summary")) {}
  static PortList ProvidedPorts() {
    return {InputPort<std::vector<int>>("ids", std::vector<int>{}, ""),
            InputPort<std::vector<std::string>>("names", std::vector<std::string>{}, ""),
            InputPort<std::vector<Pose2D>>("poses", std::vector<Pose2D>{}, ""),
            OutputPort<std::string>("summary")};
  }

 protected:
  NodeStatus Run() override {
    std::string s;
    for (int i : ids_.Get()) s += std::to_string(i) + " ";
    s += "|";
    for (const std::string& n : names_.Get()) s += "[" + n + "]";
    s += "|";
    for (const Pose2D& p : poses_.Get()) s += PortConverter<Pose2D>::ToString(p) + " ";
    summary_.Set(s);
    return NodeStatus::kSuccess;
  }

 private:
  Input<std::vector<int>> ids_;
  Input<std::vector<std::string>> names_;
  Input<std::vector<Pose2D>> poses_;
  Output<std::string> summary_;
};

// Declares a double port but asks for a Pose2D handle: a bug in the node type.
class WrongHandle : public SyncActionNode {
 public:
  explicit WrongHandle(const NodeInit& init) : p_(init.Input<Pose2D>("v")) {}
  static PortList ProvidedPorts() { return {InputPort<double>("v")}; }

 protected:
  NodeStatus Run() override { return NodeStatus::kSuccess; }

 private:
  Input<Pose2D> p_;
};

// Every way BT.CPP's default-ports tutorial gives a port its default: a value, text converted at
// load, a blackboard entry, the entry named like the port ({=}), an enum name.
class Defaults : public SyncActionNode {
 public:
  explicit Defaults(const NodeInit& init)
      : a_(init.Input<Pose2D>("a")), b_(init.Input<Pose2D>("b")), c_(init.Input<Pose2D>("c")),
        d_(init.Input<Pose2D>("d")), color_(init.Input<Color>("color")),
        out_(init.Output<std::string>("out")) {}
  static PortList ProvidedPorts() {
    return {InputPort<Pose2D>("a", Pose2D{1, 2}, "a value"),
            InputPort<Pose2D>("b", "3,4", "text, converted at load"),
            InputPort<Pose2D>("c", "{point}", "blackboard entry point"),
            InputPort<Pose2D>("d", "{=}", "blackboard entry d"),
            InputPort<Color>("color", "BLUE", "an enum by name"), OutputPort<std::string>("out")};
  }

 protected:
  NodeStatus Run() override {
    std::string s;
    for (const Pose2D* p : {&a_.Get(), &b_.Get(), &c_.Get(), &d_.Get()}) {
      s += PortConverter<Pose2D>::ToString(*p) + " ";
    }
    out_.Set(s + std::to_string(static_cast<int>(color_.Get())));
    return NodeStatus::kSuccess;
  }

 private:
  Input<Pose2D> a_, b_, c_, d_;
  Input<Color> color_;
  Output<std::string> out_;
};

class CustomPortsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(h.factory.Register<GoTo>("GoTo").ok());
    ASSERT_TRUE(h.factory.Register<Paint>("Paint").ok());
    ASSERT_TRUE(h.factory.Register<Lists>("Lists").ok());
    ASSERT_TRUE(h.factory.Register<WrongHandle>("WrongHandle").ok());
    ASSERT_TRUE(h.factory.Register<Defaults>("Defaults").ok());
    ASSERT_TRUE(h.factory
                    .RegisterScriptingEnums<Color>(
                        {{"RED", Color::kRed}, {"GREEN", Color::kGreen}, {"BLUE", Color::kBlue}})
                    .ok());
  }
  StatusOr<std::shared_ptr<const Tree>> Load(std::string_view body) {
    return Tree::FromText(testing::MainTree(body), h.factory, "custom.xml");
  }
  Harness h;
};

TEST_F(CustomPortsTest, ALiteralIsConvertedOnceAtLoadByTheConverter) {
  auto tree = h.Make(R"(<GoTo goal="1.5,-2" x="{x}" y="{y}"/>)");
  EXPECT_EQ(tree->Tick(), S) << tree->error();
  EXPECT_EQ(*tree->blackboard().TryGet<double>("x"), 1.5);
  EXPECT_EQ(*tree->blackboard().TryGet<double>("y"), -2.0);
}

TEST_F(CustomPortsTest, TheDefaultIsUsedWhenThePortIsNotSet) {
  auto tree = h.Make(R"(<GoTo x="{x}" y="{y}"/>)");
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_EQ(*tree->blackboard().TryGet<double>("x"), 1.0);
  EXPECT_EQ(*tree->blackboard().TryGet<double>("y"), 2.0);
}

TEST_F(CustomPortsTest, DefaultsGivenAsTextBindLikeXmlAttributes) {
  auto tree = h.Make(R"(<Defaults out="{out}"/>)");
  ASSERT_TRUE(tree->blackboard().Set<Pose2D>("point", Pose2D{5, 6}).ok());
  ASSERT_TRUE(tree->blackboard().Set<Pose2D>("d", Pose2D{7, 8}).ok());
  EXPECT_EQ(tree->Tick(), S) << tree->error();
  EXPECT_EQ(*tree->blackboard().TryGet<std::string>("out"), "1,2 3,4 5,6 7,8 2");
  // The XML still wins over a default; the model shows the text.
  auto given = h.Make(R"(<Defaults b="-1,-2" c="0,0" d="9,9" color="RED" out="{out}"/>)");
  EXPECT_EQ(given->Tick(), S) << given->error();
  EXPECT_EQ(*given->blackboard().TryGet<std::string>("out"), "1,2 -1,-2 0,0 9,9 0");
  EXPECT_THAT(h.factory.TreeNodesModelXml(), HasSubstr(R"(name="c" type="btrl::bt::Pose2D" default="{point}")"));
}

TEST_F(CustomPortsTest, ABadDefaultTextIsALoadError) {
  struct BadDefault : SyncActionNode {
    explicit BadDefault(const NodeInit& init) : p_(init.Input<Pose2D>("p")) {}
    static PortList ProvidedPorts() { return {InputPort<Pose2D>("p", "oops", "")}; }
    NodeStatus Run() override { return NodeStatus::kSuccess; }
    Input<Pose2D> p_;
  };
  ASSERT_TRUE(h.factory.Register<BadDefault>("BadDefault").ok());
  auto tree = Load(R"(<BadDefault/>)");
  ASSERT_FALSE(tree.ok());
  EXPECT_THAT(tree.status().message(), HasSubstr("custom.xml:3: bad value for port 'p' of BadDefault"));
}

TEST_F(CustomPortsTest, ABadLiteralIsALoadErrorNamingFileLineAndTheConvertersReason) {
  auto tree = Load(R"(<Sequence>
    <GoTo goal="1.5"/></Sequence>)");
  ASSERT_FALSE(tree.ok());
  EXPECT_THAT(tree.status().message(), HasSubstr("custom.xml:4: bad value for port 'goal' of GoTo"));
  EXPECT_THAT(tree.status().message(), HasSubstr("expected x,y (Pose2D), got \"1.5\""));
}

TEST_F(CustomPortsTest, EntriesOfACustomTypeFlowBetweenNodesAndToTheCaller) {
  auto tree = h.Make(R"(<Sequence>
      <GoTo goal="{start}" echo="{next}"/>
      <GoTo goal="{next}" x="{x}" y="{y}"/>
    </Sequence>)");
  ASSERT_TRUE(tree->blackboard().Set<Pose2D>("start", Pose2D{10, 20}).ok());
  EXPECT_EQ(tree->Tick(), S) << tree->error();
  EXPECT_EQ(*tree->blackboard().TryGet<double>("x"), 11.0);
  const Pose2D* next = tree->blackboard().TryGet<Pose2D>("next");
  ASSERT_NE(next, nullptr);
  EXPECT_EQ(next->y, 21.0);
  EXPECT_EQ(tree->blackboard().TryGet<double>("next"), nullptr);  // another type
  const Status wrong = tree->blackboard().Set<double>("next", 1.0);
  EXPECT_THAT(wrong.message(), HasSubstr("has type btrl::bt::Pose2D, not double"));
}

TEST_F(CustomPortsTest, PortsSharingAnEntryMustAgreeOnTheCustomType) {
  auto tree = Load(R"(<Sequence><GoTo goal="{p}"/><GoTo goal="0,0" x="{p}"/></Sequence>)");
  ASSERT_FALSE(tree.ok());
  EXPECT_THAT(tree.status().message(),
              HasSubstr("port 'x' of GoTo has type double, but blackboard entry 'p' already has "
                        "type btrl::bt::Pose2D"));
}

TEST_F(CustomPortsTest, SubTreeLiteralsAndScriptStringsConvertToTheCustomType) {
  auto tree = Tree::FromText(R"(<root BTCPP_format="4" main_tree_to_execute="MainTree">
      <BehaviorTree ID="MainTree"><Sequence>
        <SubTree ID="Go" target="3,4" x="{x}"/>
        <Script code="p := '7,8'"/>
        <GoTo goal="{p}" y="{y}"/>
      </Sequence></BehaviorTree>
      <BehaviorTree ID="Go"><GoTo goal="{target}" x="{x}"/></BehaviorTree></root>)",
                             h.factory, "sub.xml");
  ASSERT_TRUE(tree.ok()) << tree.status();
  auto inst = (*tree)->Instantiate();
  ASSERT_TRUE(inst.ok()) << inst.status();
  EXPECT_EQ((*inst)->Tick(), S) << (*inst)->error();
  EXPECT_EQ(*(*inst)->blackboard().TryGet<double>("x"), 3.0);
  EXPECT_EQ(*(*inst)->blackboard().TryGet<double>("y"), 8.0);
}

TEST_F(CustomPortsTest, AScriptStringThatDoesNotConvertFailsTheScriptNode) {
  auto tree = h.Make(R"(<Sequence><Script code="p := 'nope'"/><GoTo goal="{p}"/></Sequence>)");
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_THAT(tree->error().message(), HasSubstr("expected x,y (Pose2D)"));
}

TEST_F(CustomPortsTest, EnumPortsTakeRegisteredNamesOrIntegers) {
  auto tree = h.Make(R"(<Sequence>
      <Paint color="GREEN" as_int="{a}"/><Paint color=" 2 " as_int="{b}"/></Sequence>)");
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_EQ(*tree->blackboard().TryGet<int>("a"), 1);
  EXPECT_EQ(*tree->blackboard().TryGet<int>("b"), 2);
  auto bad = Load(R"(<Paint color="PURPLE"/>)");
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.status().message(),
              HasSubstr("expected an enum name registered with RegisterScriptingEnums, or an "
                        "integer (btrl::bt::Color), got \"PURPLE\""));
}

TEST_F(CustomPortsTest, ScriptsAssignAndCompareEnumEntries) {
  auto tree = h.Make(R"(<Sequence>
      <Script code="c := BLUE"/>
      <Paint color="{c}" as_int="{n}"/>
      <ScriptCondition code="c == BLUE &amp;&amp; n == 2"/>
      <Script code="c = 0"/>
      <ScriptCondition code="c == RED"/>
    </Sequence>)");
  EXPECT_EQ(tree->Tick(), S) << tree->error();
  EXPECT_EQ(*tree->blackboard().TryGet<Color>("c"), Color::kRed);
}

TEST_F(CustomPortsTest, SwitchMatchesCasesByEnumName) {
  auto tree = h.Make(R"(<Sequence>
      <Paint color="{c}"/>
      <Switch3 variable="{c}" case_1="RED" case_2="BLUE" case_3="1">
        <Sync name="red"/><Sync name="blue"/><Sync name="one"/><Sync name="default"/>
      </Switch3>
    </Sequence>)");
  ASSERT_TRUE(tree->blackboard().Set<Color>("c", Color::kBlue).ok());
  EXPECT_EQ(tree->Tick(), S) << tree->error();
  ASSERT_TRUE(tree->blackboard().Set<Color>("c", Color::kGreen).ok());  // GREEN == 1
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h.host.log(), ElementsAre("blue:run", "one:run"));
}

TEST_F(CustomPortsTest, SwitchOnAStringOrNumberEntryAlsoMatchesEnumNames) {
  auto tree = h.Make(R"(
      <Switch2 variable="{v}" case_1="GREEN" case_2="BLUE">
        <Sync name="green"/><Sync name="blue"/><Sync name="default"/>
      </Switch2>)");
  ASSERT_TRUE(tree->blackboard().Set<std::string>("v", "BLUE").ok());
  EXPECT_EQ(tree->Tick(), S);
  ASSERT_TRUE(tree->blackboard().Set<double>("v", 1.0).ok());
  EXPECT_EQ(tree->Tick(), S);
  ASSERT_TRUE(tree->blackboard().Set<std::string>("v", "PURPLE").ok());
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h.host.log(), ElementsAre("blue:run", "green:run", "default:run"));
}

TEST_F(CustomPortsTest, VectorPortsOfAnyConvertibleElement) {
  auto tree = h.Make(
      R"(<Lists ids="1;2; 3" names="a;b c;" poses="1,2;3.5,-4" summary="{s}"/>)");
  EXPECT_EQ(tree->Tick(), S) << tree->error();
  EXPECT_EQ(*tree->blackboard().TryGet<std::string>("s"), "1 2 3 |[a][b c][]|1,2 3.5,-4 ");
  auto empty = h.Make(R"(<Lists ids="" summary="{s}"/>)");
  EXPECT_EQ(empty->Tick(), S);
  EXPECT_EQ(*empty->blackboard().TryGet<std::string>("s"), "||");
}

TEST_F(CustomPortsTest, ABadVectorElementIsNamed) {
  auto tree = Load(R"(<Lists ids="1;x;3"/>)");
  ASSERT_FALSE(tree.ok());
  EXPECT_THAT(tree.status().message(),
              HasSubstr("expected ';'-separated int (std::vector<int>), element 1 \"x\""));
  auto poses = Load(R"(<Lists poses="1,2;3"/>)");
  ASSERT_FALSE(poses.ok());
  EXPECT_THAT(poses.status().message(), HasSubstr("element 1 \"3\": expected x,y (Pose2D)"));
}

TEST_F(CustomPortsTest, TreeNodesModelNamesTheCustomTypesAndFormatsDefaults) {
  const std::string model = h.factory.TreeNodesModelXml();
  EXPECT_THAT(model, HasSubstr(R"(<input_port name="goal" type="btrl::bt::Pose2D" default="1,2">)"));
  EXPECT_THAT(model, HasSubstr(R"(<input_port name="color" type="btrl::bt::Color"/>)"));
  EXPECT_THAT(model, HasSubstr(R"(name="ids" type="std::vector&lt;int&gt;")"));  // XML-escaped
  EXPECT_THAT(model, HasSubstr(R"(name="names" type="std::vector&lt;std::string&gt;")"));
}

TEST_F(CustomPortsTest, AHandleOfAnotherTypeThanDeclaredFailsInstantiation) {
  auto tree = Load(R"(<WrongHandle v="1"/>)");
  ASSERT_TRUE(tree.ok()) << tree.status();
  auto inst = (*tree)->Instantiate();
  ASSERT_FALSE(inst.ok());
  EXPECT_THAT(inst.status().message(),
              HasSubstr("asks for port 'v' as btrl::bt::Pose2D, but declares it double"));
}

TEST(CustomValueTest, AssigningTheSameTypeKeepsTheObjectsAddress) {
  PortValue a = MakePortValue<Pose2D>(Pose2D{1, 2});
  const void* where = std::get<CustomValue>(a).get();
  a = MakePortValue<Pose2D>(Pose2D{3, 4});
  EXPECT_EQ(std::get<CustomValue>(a).get(), where);
  EXPECT_EQ(ValuePointer<Pose2D>(a)->x, 3.0);
  EXPECT_EQ(FormatPortValue(a), "3,4");
  PortValue copy = a;
  EXPECT_NE(std::get<CustomValue>(copy).get(), where);
  EXPECT_TRUE(ValueTypeOfValue(copy) == ValueTypeOf<Pose2D>());
  EXPECT_FALSE(ValueTypeOf<Pose2D>() == ValueTypeOf<Color>());
  // Equality: T's operator== (enums, vectors of comparable elements), else the formatted text.
  EXPECT_TRUE(copy == a);
  EXPECT_FALSE(MakePortValue<Pose2D>(Pose2D{3, 5}) == a);
  EXPECT_TRUE(MakePortValue<Color>(Color::kRed) == MakePortValue<Color>(Color::kRed));
  EXPECT_TRUE(MakePortValue<std::vector<int>>({1, 2}) == MakePortValue<std::vector<int>>({1, 2}));
  EXPECT_FALSE(MakePortValue<std::vector<Pose2D>>({Pose2D{}}) ==
               MakePortValue<std::vector<Pose2D>>({}));
}

}  // namespace
}  // namespace btrl::bt
