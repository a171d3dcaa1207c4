// Script: BehaviorTree.CPP v4's scripting language (the `code` of Script / ScriptCondition, the
// pre/post-condition attributes, Precondition's `if`), compiled once at load time into a flat
// expression array whose blackboard keys are already resolved to slot indices, and evaluated on the
// tick path without parsing or looking up strings.
//
//   statements  := expr (';' expr)* [';']
//   expr        := key (':=' | '=' | '+=' | '-=' | '*=' | '/=') expr | ternary
//   ternary     := or ['?' expr ':' expr]
//   or / and    := '||' / '&&'            (short-circuit)
//   bitwise     := '|' '^' '&'            (on integral numbers)
//   comparison  := '==' '!=' '<' '<=' '>' '>='
//   concat      := '..'                   (strings; numbers are formatted)
//   sum/product := '+' '-' / '*' '/'      ('+' on two strings concatenates)
//   unary       := '-' '!' '~'
//   primary     := number (42, 3.5, 1e-3, 0x1F) | 'string' | "string" | true | false
//                | key | @key (root blackboard) | ENUM (registered by the application) | '(' expr ')'
//
// Values are numbers (double), booleans and strings. `:=` creates (or overwrites) an entry; `=`
// and the compound assignments need an entry that exists (set, or used by a port). Reading an unset
// entry, or an operator on values it does not take, fails the evaluation with a message; the node
// that runs the script then fails. Compile errors name the column: "col 7: expected an operand".
//
// Thread safety: a compiled Script is immutable; Eval touches only the slots it is given.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/bt/blackboard.h"
#include "core/bt/port.h"
#include "core/common/status.h"

namespace btrl::bt::internal {

struct ScriptValue {
  enum class Type : uint8_t { kEmpty, kBool, kNumber, kString };
  Type type = Type::kEmpty;
  bool boolean = false;
  double number = 0.0;
  std::string text;

  static ScriptValue Bool(bool b) { ScriptValue v; v.type = Type::kBool; v.boolean = b; return v; }
  static ScriptValue Number(double d) {
    ScriptValue v;
    v.type = Type::kNumber;
    v.number = d;
    return v;
  }
  static ScriptValue String(std::string s) {
    ScriptValue v;
    v.type = Type::kString;
    v.text = std::move(s);
    return v;
  }
};

enum class ScriptOp : uint8_t {
  kNumber, kString, kBool, kKey,
  kNeg, kNot, kBitNot,
  kAdd, kSub, kMul, kDiv, kConcat, kBitAnd, kBitOr, kBitXor,
  kEq, kNe, kLt, kLe, kGt, kGe,
  kAnd, kOr, kTernary,
  kCreate, kAssign, kAddAssign, kSubAssign, kMulAssign, kDivAssign,
};

struct ScriptExpr {
  ScriptOp op = ScriptOp::kNumber;
  int32_t a = -1, b = -1, c = -1;  // operand expressions
  int32_t slot = -1;                // kKey and assignments: the blackboard slot
  int32_t col = 0;                  // 1-based column in the script, for messages
  double number = 0.0;              // kNumber; kBool: 0 or 1
  std::string text;                 // kString; kKey: the key as written
};

struct Script {
  std::string text;
  std::vector<ScriptExpr> exprs;
  std::vector<int32_t> statements;  // top-level expressions, in order
};

// Resolves a key of the script (`root` for @key) to a slot index.
using ScriptKeyResolver = std::function<int(std::string_view key, bool root)>;
using ScriptEnums = std::map<std::string, int, std::less<>>;

// Compiles `text`; errors are InvalidArgument "col N: reason" (the caller adds file, line, node).
// An empty (or blank) script is an error when `allow_empty` is false.
StatusOr<Script> CompileScript(std::string_view text, const ScriptKeyResolver& resolve,
                               const ScriptEnums& enums, bool allow_empty = false);

// Where Eval reads and writes: the instance's slots, and per slot whether a port declared it (so
// `=` may assign it before it was set) and the slot's key for messages.
struct ScriptEnv {
  Slot* slots = nullptr;
  const std::vector<uint8_t>* declared = nullptr;  // may be null: nothing declared
  const std::vector<std::string>* keys = nullptr;  // may be null
  const EnumTable* enums = nullptr;                // may be null: enum entries take numbers only
};

// Runs every statement; *result is the last one's value.
Status EvalScript(const Script& script, const ScriptEnv& env, ScriptValue* result);

// The value as a condition: booleans, numbers (!= 0), "true"/"false"/"1"/"0".
StatusOr<bool> ScriptTruth(const ScriptValue& v);

// Converts a script value to a port value of `type` (a number to int must be integral).
StatusOr<PortValue> ScriptToPort(const ScriptValue& v, PortType type);
// As ScriptToPort, to the type of `like` (a custom type: an enum from a number or a name in
// `enums`, any custom type from its text).
StatusOr<PortValue> ScriptToPortLike(const ScriptValue& v, const PortValue& like,
                                     const EnumTable* enums);
// Enums become numbers, other custom values their text.
ScriptValue PortToScript(const PortValue& v);

// The static type a script's assignment gives a new entry: the type of expression `e` as far as it
// can be told from the script (`slot_type` gives the typed slots), or -1 when unknown.
int InferScriptType(const Script& script, int32_t e, const std::function<int(int slot)>& slot_type);

}  // namespace btrl::bt::internal
