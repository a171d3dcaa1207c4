// Specs of the scripting language (BT.CPP v4's): each operator, assignment rules, keys, enums and
// compile errors that point at the column. Scripts are compiled once, then evaluated.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>

#include "core/bt/internal/script.h"
#include "core/bt/testing/fake_nodes.h"
#include "core/bt/tree.h"

namespace btrl::bt::internal {
namespace {

using ::testing::HasSubstr;

// A tiny blackboard: keys become slots on first use; a slot's type is fixed by Seed or is double.
class ScriptBench {
 public:
  ScriptBench() { enums_ = {{"RED", 1}, {"GREEN", 2}, {"BLUE", 4}}; }

  template <class T>
  void Seed(const std::string& key, T v) {
    Slot& s = slots_[Resolve(key, false)];
    s.value = PortValue(std::in_place_type<T>, v);
    s.set = true;
    s.dynamic = false;  // typed, as an entry a port uses
  }

  StatusOr<ScriptValue> Run(std::string_view text) {
    const ScriptKeyResolver resolve = [this](std::string_view k, bool root) {
      return Resolve(std::string(root ? "@" : "") + std::string(k), root);
    };
    BTRL_ASSIGN_OR_RETURN(Script script, CompileScript(text, resolve, enums_));
    ScriptValue out;
    BTRL_RETURN_IF_ERROR(EvalScript(script, ScriptEnv{slots_.data(), &declared_, nullptr}, &out));
    return out;
  }

  double Number(std::string_view text) {
    auto v = Run(text);
    EXPECT_TRUE(v.ok()) << text << ": " << v.status();
    if (!v.ok()) return -12345;
    EXPECT_EQ(v->type, ScriptValue::Type::kNumber) << text;
    return v->number;
  }
  bool Bool(std::string_view text) {
    auto v = Run(text);
    EXPECT_TRUE(v.ok()) << text << ": " << v.status();
    if (!v.ok()) return false;
    EXPECT_EQ(v->type, ScriptValue::Type::kBool) << text;
    return v->boolean;
  }
  std::string Text(std::string_view text) {
    auto v = Run(text);
    EXPECT_TRUE(v.ok()) << text << ": " << v.status();
    if (!v.ok()) return "<error>";
    EXPECT_EQ(v->type, ScriptValue::Type::kString) << text;
    return v->text;
  }
  std::string Error(std::string_view text) {
    auto v = Run(text);
    EXPECT_FALSE(v.ok()) << text << " evaluated";
    return v.ok() ? "" : v.status().message();
  }
  const PortValue& Value(const std::string& key) { return slots_[Resolve(key, false)].value; }

 private:
  int Resolve(const std::string& key, bool) {
    auto it = index_.find(key);
    if (it != index_.end()) return it->second;
    // Fixed capacity so that pointers stay valid.
    slots_[index_.size()] = Slot{PortValue(0.0), false};
    slots_[index_.size()].dynamic = true;
    const int i = static_cast<int>(index_.size());
    index_[key] = i;
    return i;
  }

  std::map<std::string, int> index_;
  std::vector<Slot> slots_ = std::vector<Slot>(64);
  std::vector<uint8_t> declared_ = std::vector<uint8_t>(64, 0);
  ScriptEnums enums_;
};

TEST(ScriptTest, ArithmeticFollowsPrecedenceAndParentheses) {
  ScriptBench b;
  EXPECT_EQ(b.Number("1 + 2 * 3"), 7);
  EXPECT_EQ(b.Number("(1 + 2) * 3"), 9);
  EXPECT_EQ(b.Number("10 - 4 - 3"), 3) << "left-associative";
  EXPECT_EQ(b.Number("7 / 2"), 3.5);
  EXPECT_EQ(b.Number("-3 + 5"), 2);
  EXPECT_EQ(b.Number("- (2 * 4)"), -8);
  EXPECT_EQ(b.Number("0x1F"), 31);
  EXPECT_EQ(b.Number("1.5e2"), 150);
  EXPECT_THAT(b.Error("1 / 0"), HasSubstr("division by zero"));
}

TEST(ScriptTest, ComparisonsAndLogicYieldBooleans) {
  ScriptBench b;
  EXPECT_TRUE(b.Bool("3 > 2"));
  EXPECT_FALSE(b.Bool("3 < 2"));
  EXPECT_TRUE(b.Bool("2 <= 2 && 2 >= 2"));
  EXPECT_TRUE(b.Bool("1 == 1.0"));
  EXPECT_TRUE(b.Bool("1 != 2"));
  EXPECT_TRUE(b.Bool("false || true"));
  EXPECT_FALSE(b.Bool("true && false"));
  EXPECT_TRUE(b.Bool("!false"));
  EXPECT_TRUE(b.Bool("'abc' == 'abc'"));
  EXPECT_TRUE(b.Bool("'abc' < 'abd'"));
}

TEST(ScriptTest, LogicalOperatorsShortCircuit) {
  ScriptBench b;
  // `missing` is never set: evaluating it would fail.
  EXPECT_FALSE(b.Bool("false && missing"));
  EXPECT_TRUE(b.Bool("true || missing"));
  EXPECT_THAT(b.Error("true && missing"), HasSubstr("'missing' is not set"));
}

TEST(ScriptTest, BitwiseOperatorsWorkOnIntegralNumbers) {
  ScriptBench b;
  EXPECT_EQ(b.Number("6 & 3"), 2);
  EXPECT_EQ(b.Number("6 | 3"), 7);
  EXPECT_EQ(b.Number("6 ^ 3"), 5);
  EXPECT_EQ(b.Number("~0"), -1);
  EXPECT_EQ(b.Number("RED | BLUE"), 5) << "enums are integers";
  EXPECT_THAT(b.Error("1.5 & 1"), HasSubstr("integral"));
}

TEST(ScriptTest, TernaryPicksABranch) {
  ScriptBench b;
  EXPECT_EQ(b.Text("2 > 1 ? 'yes' : 'no'"), "yes");
  EXPECT_EQ(b.Number("false ? 1 : 2"), 2);
  EXPECT_EQ(b.Number("true ? false ? 1 : 2 : 3"), 2) << "nested";
}

TEST(ScriptTest, StringsConcatenateWithDotDot) {
  ScriptBench b;
  EXPECT_EQ(b.Text("'hello' .. ' ' .. 'world'"), "hello world");
  EXPECT_EQ(b.Text("'n=' .. 42"), "n=42") << "numbers are formatted";
  EXPECT_EQ(b.Text("\"double\" .. 'single'"), "doublesingle");
  EXPECT_EQ(b.Text("'a' + 'b'"), "ab");
  EXPECT_THAT(b.Error("'a' - 1"), HasSubstr("arithmetic needs numbers"));
}

TEST(ScriptTest, ColonEqualsCreatesAndEqualsNeedsAnExistingEntry) {
  ScriptBench b;
  EXPECT_THAT(b.Error("x = 1"), HasSubstr("'x' does not exist; create it with :="));
  EXPECT_EQ(b.Number("x := 1; x = x + 1; x"), 2);
  EXPECT_EQ(b.Number("x += 3; x -= 1; x *= 2; x /= 4; x"), 2);
  EXPECT_THAT(b.Error("y += 1"), HasSubstr("'y' does not exist"));
}

TEST(ScriptTest, AssignmentConvertsToTheEntrysType) {
  ScriptBench b;
  b.Seed<int>("count", 1);
  b.Seed<std::string>("msg", "");
  b.Seed<bool>("flag", false);
  EXPECT_EQ(b.Number("count = count + 2"), 3);
  EXPECT_EQ(std::get<int>(b.Value("count")), 3);
  EXPECT_THAT(b.Error("count = 2.5"), HasSubstr("integral"));
  b.Run("msg = 'n=' .. count").status();
  EXPECT_EQ(std::get<std::string>(b.Value("msg")), "n=3");
  ASSERT_TRUE(b.Run("flag = count > 2").ok());
  EXPECT_TRUE(std::get<bool>(b.Value("flag")));
}

TEST(ScriptTest, RootKeysAreSeparateFromLocalKeys) {
  ScriptBench b;
  EXPECT_EQ(b.Number("@a := 5; a := 1; @a + a"), 6);
}

TEST(ScriptTest, EnumsAreConstantsThatCannotBeAssigned) {
  ScriptBench b;
  EXPECT_EQ(b.Number("GREEN"), 2);
  EXPECT_TRUE(b.Bool("color := BLUE; color == BLUE"));
  EXPECT_THAT(b.Error("RED := 3"), HasSubstr("registered enum"));
}

TEST(ScriptTest, StatementsRunInOrderAndTheLastGivesTheValue) {
  ScriptBench b;
  EXPECT_EQ(b.Number("a := 1; b := a + 1; ; b * 10;"), 20);
}

TEST(ScriptTest, CompileErrorsPointAtTheColumn) {
  ScriptBench b;
  EXPECT_THAT(b.Error("1 +"), HasSubstr("col 4: expected an operand"));
  EXPECT_THAT(b.Error("x := (1 + 2"), HasSubstr("col 12: expected ')'"));
  EXPECT_THAT(b.Error("'open"), HasSubstr("col 1: unterminated string literal"));
  EXPECT_THAT(b.Error("a b"), HasSubstr("col 3: expected ';' or the end of the script"));
  EXPECT_THAT(b.Error("1 ? 2"), HasSubstr("expected ':'"));
  EXPECT_THAT(b.Error("12abc"), HasSubstr("col 1: malformed number"));
  EXPECT_THAT(b.Error("#"), HasSubstr("col 1: expected an operand"));
  EXPECT_THAT(b.Error("   "), HasSubstr("empty"));
}

TEST(ScriptTest, DeepNestingIsRefusedNotACrash) {
  ScriptBench b;
  EXPECT_THAT(b.Error(std::string(500, '(') + "1" + std::string(500, ')')),
              HasSubstr("nested too deeply"));
  EXPECT_THAT(b.Error(std::string(500, '-') + "1"), HasSubstr("nested too deeply"));
}

// Scripts in a tree: compiled at load, typed entries, errors with file, line and column.
TEST(ScriptInTreeTest, ScriptNodeWritesEntriesThatPortsAndConditionsRead) {
  testing::Harness h;
  auto tree = h.Make(R"(
    <Sequence>
      <Script code="counter := 0; msg := 'start'"/>
      <Script code="counter += 2; msg = msg .. '!'"/>
      <ScriptCondition code="counter == 2 &amp;&amp; msg == 'start!'"/>
    </Sequence>)");
  EXPECT_EQ(tree->Tick(), testing::S) << tree->error();
  EXPECT_EQ(*tree->blackboard().TryGet<double>("counter"), 2.0) << "a number entry";
  EXPECT_EQ(*tree->blackboard().TryGet<std::string>("msg"), "start!");
}

TEST(ScriptInTreeTest, ScriptAdaptsToATypedPortEntry) {
  testing::Harness h;
  auto tree = h.Make(R"(
    <Sequence>
      <Script code="dx := 0.25; dz := dx * 2"/>
      <Move name="M" dx="{dx}" dz="{dz}"/>
    </Sequence>)");
  EXPECT_EQ(tree->Tick(), testing::S) << tree->error();
  EXPECT_THAT(h.host.log(), ::testing::Contains("M:start dx=0.25 dz=0.5"));
}

TEST(ScriptInTreeTest, ACompileErrorNamesFileLineAndColumn) {
  testing::Harness h;
  auto tree = Tree::FromText(testing::MainTree(R"(<Script code="a := 1 +* 2"/>)"), h.factory,
                             "s.xml");
  ASSERT_FALSE(tree.ok());
  EXPECT_THAT(tree.status().message(), HasSubstr("s.xml:3: Script code=\"a := 1 +* 2\": col 9"));
}

TEST(ScriptInTreeTest, ARuntimeErrorFailsTheNodeAndIsRecorded) {
  testing::Harness h;
  auto tree = h.Make(R"(<Script code="x = 1"/>)");
  EXPECT_EQ(tree->Tick(), testing::F);
  EXPECT_THAT(tree->error().message(), HasSubstr("'x' does not exist"));
}

TEST(ScriptInTreeTest, RegisteredEnumsAreUsableInScripts) {
  testing::Harness h;
  enum class Color { kRed = 1, kGreen = 2 };
  ASSERT_TRUE(h.factory.RegisterScriptingEnums<Color>({{"RED", Color::kRed},
                                                       {"GREEN", Color::kGreen}}).ok());
  EXPECT_FALSE(h.factory.RegisterScriptingEnum("RED", 7).ok()) << "a conflicting value";
  auto tree = h.Make(R"(<ScriptCondition code="c := GREEN; c == 2 &amp;&amp; RED == 1"/>)");
  EXPECT_EQ(tree->Tick(), testing::S) << tree->error();
}

}  // namespace
}  // namespace btrl::bt::internal
