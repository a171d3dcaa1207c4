#include "core/bt/internal/script.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

namespace btrl::bt::internal {
namespace {

// Nesting limit: keeps hostile scripts from exhausting the stack (the fuzz test relies on it).
constexpr int kMaxNesting = 64;
constexpr size_t kMaxExprs = 1024;

bool IsIdentStart(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
bool IsIdentChar(char c) { return IsIdentStart(c) || (c >= '0' && c <= '9'); }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }

class Parser {
 public:
  Parser(std::string_view text, const ScriptKeyResolver& resolve, const ScriptEnums& enums,
         Script* out)
      : s_(text), resolve_(resolve), enums_(enums), out_(out) {}

  Status Run(bool allow_empty) {
    Skip();
    if (pos_ == s_.size()) {
      if (allow_empty) return Status::Ok();
      return Err("the script is empty");
    }
    while (pos_ < s_.size()) {
      int32_t e = -1;
      BTRL_RETURN_IF_ERROR(Expr(0, &e));
      out_->statements.push_back(e);
      Skip();
      if (pos_ == s_.size()) break;
      if (s_[pos_] != ';') return Err("expected ';' or the end of the script");
      while (pos_ < s_.size() && s_[pos_] == ';') {
        ++pos_;
        Skip();
      }
    }
    return Status::Ok();
  }

 private:
  Status Err(const std::string& what) const { return ErrAt(pos_, what); }
  Status ErrAt(size_t pos, const std::string& what) const {
    std::string near;
    if (pos < s_.size()) {
      near = " near '" + std::string(s_.substr(pos, 12)) + "'";
    } else {
      near = " at the end";
    }
    return InvalidArgumentError("col " + std::to_string(pos + 1) + ": " + what + near);
  }

  void Skip() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' ||
                                s_[pos_] == '\r')) {
      ++pos_;
    }
  }
  bool Peek(std::string_view tok) {
    Skip();
    return s_.substr(pos_, tok.size()) == tok;
  }
  bool Eat(std::string_view tok) {
    if (!Peek(tok)) return false;
    pos_ += tok.size();
    return true;
  }

  StatusOr<int32_t> Add(ScriptExpr e) {
    if (out_->exprs.size() >= kMaxExprs) return Err("the script is too long");
    out_->exprs.push_back(std::move(e));
    return static_cast<int32_t>(out_->exprs.size() - 1);
  }
  StatusOr<int32_t> Node(ScriptOp op, size_t pos, int32_t a, int32_t b = -1, int32_t c = -1) {
    ScriptExpr e;
    e.op = op;
    e.a = a;
    e.b = b;
    e.c = c;
    e.col = static_cast<int32_t>(pos + 1);
    return Add(std::move(e));
  }

  // expr := assignment | ternary
  Status Expr(int depth, int32_t* out) {
    if (depth > kMaxNesting) return Err("the script is nested too deeply");
    Skip();
    const size_t start = pos_;
    // An assignment starts with a key (or @key) followed by an assignment operator.
    size_t p = pos_;
    if (p < s_.size() && s_[p] == '@') ++p;
    if (p < s_.size() && IsIdentStart(s_[p])) {
      size_t q = p;
      while (q < s_.size() && IsIdentChar(s_[q])) ++q;
      size_t r = q;
      while (r < s_.size() && (s_[r] == ' ' || s_[r] == '\t')) ++r;
      static constexpr std::pair<std::string_view, ScriptOp> kAssign[] = {
          {":=", ScriptOp::kCreate},    {"+=", ScriptOp::kAddAssign},
          {"-=", ScriptOp::kSubAssign}, {"*=", ScriptOp::kMulAssign},
          {"/=", ScriptOp::kDivAssign}};
      ScriptOp op = ScriptOp::kNumber;
      size_t len = 0;
      for (const auto& [tok, o] : kAssign) {
        if (s_.substr(r, 2) == tok) {
          op = o;
          len = 2;
        }
      }
      if (len == 0 && r < s_.size() && s_[r] == '=' && s_.substr(r, 2) != "==") {
        op = ScriptOp::kAssign;
        len = 1;
      }
      if (len != 0) {
        const std::string_view key = s_.substr(p, q - p);
        if (enums_.count(key) != 0) {
          return ErrAt(p, "cannot assign to '" + std::string(key) + "', a registered enum value");
        }
        if (key == "true" || key == "false") return ErrAt(p, "cannot assign to a boolean");
        pos_ = r + len;
        int32_t rhs = -1;
        BTRL_RETURN_IF_ERROR(Expr(depth + 1, &rhs));
        ScriptExpr e;
        e.op = op;
        e.a = rhs;
        e.col = static_cast<int32_t>(start + 1);
        e.text = std::string(s_.substr(start, q - start));
        e.slot = resolve_(key, s_[start] == '@');
        if (e.slot < 0) return ErrAt(start, "cannot use key '" + e.text + "' here");
        BTRL_ASSIGN_OR_RETURN(*out, Add(std::move(e)));
        return Status::Ok();
      }
    }
    return Ternary(depth, out);
  }

  Status Ternary(int depth, int32_t* out) {
    BTRL_RETURN_IF_ERROR(Binary(0, depth, out));
    Skip();
    const size_t pos = pos_;
    if (!Eat("?")) return Status::Ok();
    int32_t then = -1;
    int32_t other = -1;
    BTRL_RETURN_IF_ERROR(Expr(depth + 1, &then));
    if (!Eat(":")) return Err("expected ':' of the ternary ?:");
    BTRL_RETURN_IF_ERROR(Expr(depth + 1, &other));
    BTRL_ASSIGN_OR_RETURN(*out, Node(ScriptOp::kTernary, pos, *out, then, other));
    return Status::Ok();
  }

  // Binary operators by precedence level, lowest first.
  struct BinOp {
    std::string_view tok;
    ScriptOp op;
  };
  static constexpr int kLevels = 8;
  bool MatchOp(int level, ScriptOp* op) {
    static const std::vector<BinOp> kOps[kLevels] = {
        {{"||", ScriptOp::kOr}},
        {{"&&", ScriptOp::kAnd}},
        {{"|", ScriptOp::kBitOr}},
        {{"^", ScriptOp::kBitXor}},
        {{"&", ScriptOp::kBitAnd}},
        {{"==", ScriptOp::kEq}, {"!=", ScriptOp::kNe}, {"<=", ScriptOp::kLe},
         {">=", ScriptOp::kGe}, {"<", ScriptOp::kLt}, {">", ScriptOp::kGt}},
        {{"..", ScriptOp::kConcat}, {"+", ScriptOp::kAdd}, {"-", ScriptOp::kSub}},
        {{"*", ScriptOp::kMul}, {"/", ScriptOp::kDiv}},
    };
    Skip();
    for (const BinOp& b : kOps[level]) {
      if (s_.substr(pos_, b.tok.size()) != b.tok) continue;
      // '|' is not '||', '&' is not '&&', '+' is not '+=', ...
      const char next = pos_ + b.tok.size() < s_.size() ? s_[pos_ + b.tok.size()] : '\0';
      if ((b.tok == "|" && next == '|') || (b.tok == "&" && next == '&')) continue;
      if (b.tok.size() == 1 && next == '=' && b.tok != "<" && b.tok != ">") continue;
      *op = b.op;
      pos_ += b.tok.size();
      return true;
    }
    return false;
  }

  Status Binary(int level, int depth, int32_t* out) {
    if (depth > kMaxNesting) return Err("the script is nested too deeply");
    if (level == kLevels) return Unary(depth, out);
    BTRL_RETURN_IF_ERROR(Binary(level + 1, depth, out));
    while (true) {
      Skip();
      const size_t pos = pos_;
      ScriptOp op;
      if (!MatchOp(level, &op)) return Status::Ok();
      int32_t rhs = -1;
      BTRL_RETURN_IF_ERROR(Binary(level + 1, depth, &rhs));
      BTRL_ASSIGN_OR_RETURN(*out, Node(op, pos, *out, rhs));
    }
  }

  Status Unary(int depth, int32_t* out) {
    if (depth > kMaxNesting) return Err("the script is nested too deeply");
    Skip();
    const size_t pos = pos_;
    ScriptOp op;
    if (Eat("-")) {
      op = ScriptOp::kNeg;
    } else if (pos_ < s_.size() && s_[pos_] == '!' && s_.substr(pos_, 2) != "!=") {
      ++pos_;
      op = ScriptOp::kNot;
    } else if (Eat("~")) {
      op = ScriptOp::kBitNot;
    } else {
      return Primary(depth, out);
    }
    int32_t operand = -1;
    BTRL_RETURN_IF_ERROR(Unary(depth + 1, &operand));
    BTRL_ASSIGN_OR_RETURN(*out, Node(op, pos, operand));
    return Status::Ok();
  }

  Status Primary(int depth, int32_t* out) {
    Skip();
    if (pos_ == s_.size()) return Err("expected an operand");
    const size_t start = pos_;
    const char c = s_[pos_];
    ScriptExpr e;
    e.col = static_cast<int32_t>(start + 1);
    if (c == '(') {
      ++pos_;
      BTRL_RETURN_IF_ERROR(Expr(depth + 1, out));
      if (!Eat(")")) return Err("expected ')'");
      return Status::Ok();
    }
    if (c == '\'' || c == '"') {
      const size_t close = s_.find(c, pos_ + 1);
      if (close == std::string_view::npos) return Err("unterminated string literal");
      e.op = ScriptOp::kString;
      e.text = std::string(s_.substr(pos_ + 1, close - pos_ - 1));
      pos_ = close + 1;
    } else if (IsDigit(c) || (c == '.' && pos_ + 1 < s_.size() && IsDigit(s_[pos_ + 1]))) {
      BTRL_RETURN_IF_ERROR(Number(&e.number));
      e.op = ScriptOp::kNumber;
    } else if (c == '@' || IsIdentStart(c)) {
      size_t p = pos_ + (c == '@' ? 1 : 0);
      if (p >= s_.size() || !IsIdentStart(s_[p])) return Err("expected a key name after '@'");
      size_t q = p;
      while (q < s_.size() && IsIdentChar(s_[q])) ++q;
      const std::string_view name = s_.substr(p, q - p);
      pos_ = q;
      if (c != '@' && (name == "true" || name == "false")) {
        e.op = ScriptOp::kBool;
        e.number = name == "true" ? 1.0 : 0.0;
      } else if (auto it = enums_.find(name); c != '@' && it != enums_.end()) {
        e.op = ScriptOp::kNumber;
        e.number = it->second;
      } else {
        e.op = ScriptOp::kKey;
        e.text = std::string(s_.substr(start, q - start));
        e.slot = resolve_(name, c == '@');
        if (e.slot < 0) return ErrAt(start, "cannot use key '" + e.text + "' here");
      }
    } else {
      return Err("expected an operand (a number, 'string', key, true, false or '(')");
    }
    BTRL_ASSIGN_OR_RETURN(*out, Add(std::move(e)));
    return Status::Ok();
  }

  Status Number(double* out) {
    const size_t start = pos_;
    if (s_.substr(pos_, 2) == "0x" || s_.substr(pos_, 2) == "0X") {
      pos_ += 2;
      const size_t digits = pos_;
      uint64_t v = 0;
      const auto [end, ec] = std::from_chars(s_.data() + pos_, s_.data() + s_.size(), v, 16);
      if (ec != std::errc() || end == s_.data() + digits) return ErrAt(start, "malformed hex number");
      pos_ = static_cast<size_t>(end - s_.data());
      *out = static_cast<double>(v);
    } else {
      const auto [end, ec] = std::from_chars(s_.data() + pos_, s_.data() + s_.size(), *out);
      if (ec != std::errc() || !std::isfinite(*out)) return ErrAt(start, "malformed number");
      pos_ = static_cast<size_t>(end - s_.data());
    }
    if (pos_ < s_.size() && IsIdentChar(s_[pos_])) return ErrAt(start, "malformed number");
    return Status::Ok();
  }

  std::string_view s_;
  size_t pos_ = 0;
  const ScriptKeyResolver& resolve_;
  const ScriptEnums& enums_;
  Script* out_;
};

std::string FormatNumber(double d) {
  if (std::nearbyint(d) == d && std::fabs(d) < 1e15) {
    return std::to_string(static_cast<int64_t>(d));
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", d);
  return buf;
}

std::string AsText(const ScriptValue& v) {
  switch (v.type) {
    case ScriptValue::Type::kBool: return v.boolean ? "true" : "false";
    case ScriptValue::Type::kNumber: return FormatNumber(v.number);
    case ScriptValue::Type::kString: return v.text;
    case ScriptValue::Type::kEmpty: return "";
  }
  return "";
}

const char* TypeName(const ScriptValue& v) {
  switch (v.type) {
    case ScriptValue::Type::kBool: return "a boolean";
    case ScriptValue::Type::kNumber: return "a number";
    case ScriptValue::Type::kString: return "a string";
    case ScriptValue::Type::kEmpty: return "nothing";
  }
  return "?";
}

// A number from a value: numbers, booleans (0/1), strings that are numbers.
bool ToNumber(const ScriptValue& v, double* out) {
  switch (v.type) {
    case ScriptValue::Type::kNumber: *out = v.number; return true;
    case ScriptValue::Type::kBool: *out = v.boolean ? 1.0 : 0.0; return true;
    case ScriptValue::Type::kString: {
      const auto [end, ec] = std::from_chars(v.text.data(), v.text.data() + v.text.size(), *out);
      return !v.text.empty() && ec == std::errc() && end == v.text.data() + v.text.size();
    }
    case ScriptValue::Type::kEmpty: return false;
  }
  return false;
}

bool ToInteger(const ScriptValue& v, int64_t* out) {
  double d = 0;
  if (!ToNumber(v, &d) || std::nearbyint(d) != d || std::fabs(d) > 9.0e15) return false;
  *out = static_cast<int64_t>(d);
  return true;
}

PortType NaturalType(const ScriptValue& v) {
  switch (v.type) {
    case ScriptValue::Type::kBool: return PortType::kBool;
    case ScriptValue::Type::kNumber: return PortType::kDouble;
    default: return PortType::kString;
  }
}

class Evaluator {
 public:
  Evaluator(const Script& s, const ScriptEnv& env) : s_(s), env_(env) {}

  Status Eval(int32_t i, ScriptValue* out) {
    const ScriptExpr& e = s_.exprs[i];
    switch (e.op) {
      case ScriptOp::kNumber: *out = ScriptValue::Number(e.number); return Status::Ok();
      case ScriptOp::kBool: *out = ScriptValue::Bool(e.number != 0.0); return Status::Ok();
      case ScriptOp::kString: *out = ScriptValue::String(e.text); return Status::Ok();
      case ScriptOp::kKey: {
        const Slot& slot = env_.slots[e.slot];
        if (!slot.set) return Error(e, "blackboard entry '" + e.text + "' is not set");
        *out = PortToScript(slot.value);
        return Status::Ok();
      }
      case ScriptOp::kNeg:
      case ScriptOp::kNot:
      case ScriptOp::kBitNot: return EvalUnary(e, out);
      case ScriptOp::kAnd:
      case ScriptOp::kOr: {
        ScriptValue l;
        BTRL_RETURN_IF_ERROR(Eval(e.a, &l));
        BTRL_ASSIGN_OR_RETURN(const bool lb, Truth(e, l));
        if (lb == (e.op == ScriptOp::kOr)) {
          *out = ScriptValue::Bool(lb);
          return Status::Ok();
        }
        ScriptValue r;
        BTRL_RETURN_IF_ERROR(Eval(e.b, &r));
        BTRL_ASSIGN_OR_RETURN(const bool rb, Truth(e, r));
        *out = ScriptValue::Bool(rb);
        return Status::Ok();
      }
      case ScriptOp::kTernary: {
        ScriptValue c;
        BTRL_RETURN_IF_ERROR(Eval(e.a, &c));
        BTRL_ASSIGN_OR_RETURN(const bool cb, Truth(e, c));
        return Eval(cb ? e.b : e.c, out);
      }
      case ScriptOp::kCreate:
      case ScriptOp::kAssign:
      case ScriptOp::kAddAssign:
      case ScriptOp::kSubAssign:
      case ScriptOp::kMulAssign:
      case ScriptOp::kDivAssign: return EvalAssign(e, out);
      default: {
        ScriptValue l;
        ScriptValue r;
        BTRL_RETURN_IF_ERROR(Eval(e.a, &l));
        BTRL_RETURN_IF_ERROR(Eval(e.b, &r));
        return Binary(e, e.op, l, r, out);
      }
    }
  }

 private:
  Status Error(const ScriptExpr& e, const std::string& what) const {
    return InvalidArgumentError("script \"" + s_.text + "\", col " + std::to_string(e.col) + ": " +
                                what);
  }

  StatusOr<bool> Truth(const ScriptExpr& e, const ScriptValue& v) const {
    auto t = ScriptTruth(v);
    if (!t.ok()) return Error(e, t.status().message());
    return *t;
  }

  Status EvalUnary(const ScriptExpr& e, ScriptValue* out) {
    ScriptValue v;
    BTRL_RETURN_IF_ERROR(Eval(e.a, &v));
    if (e.op == ScriptOp::kNot) {
      BTRL_ASSIGN_OR_RETURN(const bool b, Truth(e, v));
      *out = ScriptValue::Bool(!b);
      return Status::Ok();
    }
    if (e.op == ScriptOp::kNeg) {
      double d = 0;
      if (v.type == ScriptValue::Type::kString || !ToNumber(v, &d)) {
        return Error(e, std::string("'-' needs a number, got ") + TypeName(v));
      }
      *out = ScriptValue::Number(-d);
      return Status::Ok();
    }
    int64_t n = 0;
    if (v.type == ScriptValue::Type::kString || !ToInteger(v, &n)) {
      return Error(e, std::string("'~' needs an integral number, got ") + TypeName(v));
    }
    *out = ScriptValue::Number(static_cast<double>(~n));
    return Status::Ok();
  }

  Status Binary(const ScriptExpr& e, ScriptOp op, const ScriptValue& l, const ScriptValue& r,
                ScriptValue* out) {
    using T = ScriptValue::Type;
    if (op == ScriptOp::kConcat) {
      if (l.type == T::kEmpty || r.type == T::kEmpty) return Error(e, "'..' of nothing");
      *out = ScriptValue::String(AsText(l) + AsText(r));
      return Status::Ok();
    }
    if (op == ScriptOp::kAdd && l.type == T::kString && r.type == T::kString) {
      *out = ScriptValue::String(l.text + r.text);
      return Status::Ok();
    }
    if (op >= ScriptOp::kEq && op <= ScriptOp::kGe) return Compare(e, op, l, r, out);
    double a = 0;
    double b = 0;
    if (l.type == T::kString || r.type == T::kString || !ToNumber(l, &a) || !ToNumber(r, &b)) {
      return Error(e, std::string("arithmetic needs numbers, got ") + TypeName(l) + " and " +
                          TypeName(r));
    }
    switch (op) {
      case ScriptOp::kAdd: *out = ScriptValue::Number(a + b); return Status::Ok();
      case ScriptOp::kSub: *out = ScriptValue::Number(a - b); return Status::Ok();
      case ScriptOp::kMul: *out = ScriptValue::Number(a * b); return Status::Ok();
      case ScriptOp::kDiv:
        if (b == 0.0) return Error(e, "division by zero");
        *out = ScriptValue::Number(a / b);
        return Status::Ok();
      default: break;
    }
    int64_t x = 0;
    int64_t y = 0;
    if (!ToInteger(l, &x) || !ToInteger(r, &y)) {
      return Error(e, "bitwise operators need integral numbers");
    }
    int64_t z = 0;
    if (op == ScriptOp::kBitAnd) z = x & y;
    if (op == ScriptOp::kBitOr) z = x | y;
    if (op == ScriptOp::kBitXor) z = x ^ y;
    *out = ScriptValue::Number(static_cast<double>(z));
    return Status::Ok();
  }

  Status Compare(const ScriptExpr& e, ScriptOp op, const ScriptValue& l, const ScriptValue& r,
                 ScriptValue* out) {
    using T = ScriptValue::Type;
    int cmp = 0;
    if (l.type == T::kString && r.type == T::kString) {
      cmp = l.text.compare(r.text);
    } else {
      double a = 0;
      double b = 0;
      if (!ToNumber(l, &a) || !ToNumber(r, &b)) {
        if (op == ScriptOp::kEq || op == ScriptOp::kNe) {
          // A string that is not a number equals no number (BT.CPP compares them as text).
          const bool eq = AsText(l) == AsText(r);
          *out = ScriptValue::Bool(op == ScriptOp::kEq ? eq : !eq);
          return Status::Ok();
        }
        return Error(e, std::string("cannot compare ") + TypeName(l) + " with " + TypeName(r));
      }
      cmp = a < b ? -1 : (a > b ? 1 : 0);
    }
    bool v = false;
    switch (op) {
      case ScriptOp::kEq: v = cmp == 0; break;
      case ScriptOp::kNe: v = cmp != 0; break;
      case ScriptOp::kLt: v = cmp < 0; break;
      case ScriptOp::kLe: v = cmp <= 0; break;
      case ScriptOp::kGt: v = cmp > 0; break;
      case ScriptOp::kGe: v = cmp >= 0; break;
      default: break;
    }
    *out = ScriptValue::Bool(v);
    return Status::Ok();
  }

  Status EvalAssign(const ScriptExpr& e, ScriptValue* out) {
    Slot& slot = env_.slots[e.slot];
    const bool declared =
        env_.declared != nullptr && (*env_.declared)[static_cast<size_t>(e.slot)] != 0;
    if (e.op != ScriptOp::kCreate && !slot.set && !(e.op == ScriptOp::kAssign && declared)) {
      return Error(e, "blackboard entry '" + e.text + "' does not exist" +
                          (e.op == ScriptOp::kAssign ? "; create it with :=" : ""));
    }
    ScriptValue v;
    BTRL_RETURN_IF_ERROR(Eval(e.a, &v));
    if (e.op >= ScriptOp::kAddAssign) {
      static constexpr ScriptOp kBase[] = {ScriptOp::kAdd, ScriptOp::kSub, ScriptOp::kMul,
                                           ScriptOp::kDiv};
      const ScriptOp base = kBase[static_cast<int>(e.op) - static_cast<int>(ScriptOp::kAddAssign)];
      ScriptValue cur = PortToScript(slot.value);
      ScriptValue combined;
      BTRL_RETURN_IF_ERROR(Binary(e, base, cur, v, &combined));
      v = std::move(combined);
    }
    // A dynamic entry (no port is bound to it) takes the value's own type on :=, and when the
    // value does not convert to its current type.
    auto converted = ScriptToPortLike(v, slot.value, env_.enums);
    if (slot.dynamic && (e.op == ScriptOp::kCreate || !converted.ok())) {
      converted = ScriptToPort(v, NaturalType(v));
    }
    if (!converted.ok()) {
      return Error(e, "cannot store " + std::string(TypeName(v)) + " in '" + e.text + "' (" +
                          ValueTypeOfValue(slot.value).name() + "): " +
                          converted.status().message());
    }
    slot.value = std::move(converted).value();
    slot.set = true;
    ++slot.seq;
    *out = std::move(v);
    return Status::Ok();
  }

  const Script& s_;
  const ScriptEnv& env_;
};

}  // namespace

StatusOr<Script> CompileScript(std::string_view text, const ScriptKeyResolver& resolve,
                               const ScriptEnums& enums, bool allow_empty) {
  Script out;
  out.text = std::string(text);
  Parser parser(text, resolve, enums, &out);
  BTRL_RETURN_IF_ERROR(parser.Run(allow_empty));
  return out;
}

Status EvalScript(const Script& script, const ScriptEnv& env, ScriptValue* result) {
  Evaluator ev(script, env);
  *result = ScriptValue{};
  for (int32_t st : script.statements) BTRL_RETURN_IF_ERROR(ev.Eval(st, result));
  return Status::Ok();
}

StatusOr<bool> ScriptTruth(const ScriptValue& v) {
  switch (v.type) {
    case ScriptValue::Type::kBool: return v.boolean;
    case ScriptValue::Type::kNumber: return v.number != 0.0;
    case ScriptValue::Type::kString:
      if (v.text == "true" || v.text == "1") return true;
      if (v.text == "false" || v.text == "0") return false;
      return InvalidArgumentError("the string '" + v.text + "' is not a boolean");
    case ScriptValue::Type::kEmpty: break;
  }
  return InvalidArgumentError("the script has no value to test");
}

StatusOr<PortValue> ScriptToPort(const ScriptValue& v, PortType type) {
  using T = ScriptValue::Type;
  if (v.type == T::kEmpty) return InvalidArgumentError("no value");
  if (v.type == T::kString && type != PortType::kString) return ParsePortValue(type, v.text);
  switch (type) {
    case PortType::kBool: {
      auto b = ScriptTruth(v);
      if (!b.ok()) return b.status();
      return PortValue(*b);
    }
    case PortType::kInt:
    case PortType::kInt64: {
      int64_t n = 0;
      if (!ToInteger(v, &n)) return InvalidArgumentError("expected an integral number");
      if (type == PortType::kInt64) return PortValue(n);
      if (n < std::numeric_limits<int>::min() || n > std::numeric_limits<int>::max()) {
        return InvalidArgumentError("out of the range of int");
      }
      return PortValue(static_cast<int>(n));
    }
    case PortType::kDouble: {
      double d = 0;
      ToNumber(v, &d);
      return PortValue(d);
    }
    case PortType::kString: return PortValue(AsText(v));
    case PortType::kDoubleVector:
      if (v.type == T::kNumber) return PortValue(std::vector<double>{v.number});
      return InvalidArgumentError("expected a list of numbers");
    case PortType::kCustom: break;
  }
  return InvalidArgumentError("unsupported type");
}

StatusOr<PortValue> ScriptToPortLike(const ScriptValue& v, const PortValue& like,
                                     const EnumTable* enums) {
  const auto* c = std::get_if<CustomValue>(&like);
  if (c == nullptr || c->type() == nullptr) return ScriptToPort(v, TypeOf(like));
  const CustomType* type = c->type();
  CustomValue out(type);
  if (v.type == ScriptValue::Type::kString) {
    BTRL_RETURN_IF_ERROR(type->Parse(v.text, enums, out.get()));
    return PortValue(std::move(out));
  }
  int64_t n = 0;
  if (v.type == ScriptValue::Type::kNumber && ToInteger(v, &n) && type->FromInteger(n, out.get())) {
    return PortValue(std::move(out));
  }
  return InvalidArgumentError("expected " + std::string(type->FromInteger(0, out.get())
                                                            ? "an integral number or a name"
                                                            : "its text") +
                              " for " + type->name());
}

ScriptValue PortToScript(const PortValue& v) {
  switch (TypeOf(v)) {
    case PortType::kBool: return ScriptValue::Bool(std::get<bool>(v));
    case PortType::kInt: return ScriptValue::Number(std::get<int>(v));
    case PortType::kInt64: return ScriptValue::Number(static_cast<double>(std::get<int64_t>(v)));
    case PortType::kDouble: return ScriptValue::Number(std::get<double>(v));
    case PortType::kString: return ScriptValue::String(std::get<std::string>(v));
    case PortType::kDoubleVector: return ScriptValue::String(FormatPortValue(v));
    case PortType::kCustom: {
      const CustomValue& c = std::get<CustomValue>(v);
      if (c.get() == nullptr) return {};
      int64_t n = 0;
      if (c.type()->ToInteger(c.get(), &n)) return ScriptValue::Number(static_cast<double>(n));
      return ScriptValue::String(c.type()->Format(c.get()));
    }
  }
  return {};
}

int InferScriptType(const Script& script, int32_t i, const std::function<int(int slot)>& slot_type) {
  const ScriptExpr& e = script.exprs[i];
  switch (e.op) {
    case ScriptOp::kNumber:
    case ScriptOp::kNeg:
    case ScriptOp::kBitNot:
    case ScriptOp::kSub:
    case ScriptOp::kMul:
    case ScriptOp::kDiv:
    case ScriptOp::kBitAnd:
    case ScriptOp::kBitOr:
    case ScriptOp::kBitXor: return static_cast<int>(PortType::kDouble);
    case ScriptOp::kString:
    case ScriptOp::kConcat: return static_cast<int>(PortType::kString);
    case ScriptOp::kBool:
    case ScriptOp::kNot:
    case ScriptOp::kEq:
    case ScriptOp::kNe:
    case ScriptOp::kLt:
    case ScriptOp::kLe:
    case ScriptOp::kGt:
    case ScriptOp::kGe:
    case ScriptOp::kAnd:
    case ScriptOp::kOr: return static_cast<int>(PortType::kBool);
    case ScriptOp::kAdd: {
      const int a = InferScriptType(script, e.a, slot_type);
      return a == static_cast<int>(PortType::kString) ? a : static_cast<int>(PortType::kDouble);
    }
    case ScriptOp::kKey: return slot_type(e.slot);
    case ScriptOp::kTernary: {
      const int t = InferScriptType(script, e.b, slot_type);
      return t >= 0 ? t : InferScriptType(script, e.c, slot_type);
    }
    default: return InferScriptType(script, e.a, slot_type);
  }
}

}  // namespace btrl::bt::internal
