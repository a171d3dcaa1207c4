#include "core/bt/port.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "core/bt/internal/text.h"

namespace btrl::bt {
namespace {

using internal::Quoted;
using internal::Trim;

template <class Int>
StatusOr<PortValue> ParseInteger(std::string_view text, const char* type_name) {
  const std::string_view t = Trim(text);
  Int v{};
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc() || end != t.data() + t.size()) {
    const char* what = ec == std::errc::result_out_of_range ? "an integer in range" : "an integer";
    return InvalidArgumentError(std::string("expected ") + what + " (" + type_name + "), got " +
                                Quoted(text));
  }
  return PortValue(std::in_place_type<Int>, v);
}

// A finite or infinite double; NaN is rejected because no port means "not a number".
StatusOr<double> ParseDouble(std::string_view text) {
  const std::string_view t = Trim(text);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || ec != std::errc() || end != t.data() + t.size() || std::isnan(v)) {
    return InvalidArgumentError("expected a number (double), got " + Quoted(text));
  }
  return v;
}

StatusOr<PortValue> ParseBool(std::string_view text) {
  const std::string_view t = Trim(text);
  if (t == "true" || t == "True" || t == "TRUE" || t == "1") return PortValue(true);
  if (t == "false" || t == "False" || t == "FALSE" || t == "0") return PortValue(false);
  return InvalidArgumentError("expected true or false (bool), got " + Quoted(text));
}

StatusOr<PortValue> ParseDoubleVector(std::string_view text) {
  std::vector<double> out;
  if (Trim(text).empty()) return PortValue(std::move(out));
  size_t start = 0;
  while (true) {
    const size_t semi = text.find(';', start);
    const std::string_view part =
        text.substr(start, semi == std::string_view::npos ? std::string_view::npos : semi - start);
    auto v = ParseDouble(part);
    if (!v.ok()) {
      return InvalidArgumentError("expected ';'-separated numbers (std::vector<double>), got " +
                                  Quoted(text) + ": element " + Quoted(part) + " is not a number");
    }
    out.push_back(*v);
    if (semi == std::string_view::npos) break;
    start = semi + 1;
  }
  return PortValue(std::move(out));
}

std::string FormatDouble(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  // Prefer the shortest form that reads back to the same value ("0.1", not "0.10000000000000001").
  for (int precision = 1; precision <= 17; ++precision) {
    char shorter[32];
    std::snprintf(shorter, sizeof(shorter), "%.*g", precision, v);
    if (std::strtod(shorter, nullptr) == v) return shorter;
  }
  return buf;
}

bool IsIdentifier(std::string_view s) {
  if (s.empty()) return false;
  const auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (!alpha(s.front())) return false;
  for (char c : s) {
    if (!alpha(c) && !digit(c) && c != '_') return false;
  }
  return true;
}

}  // namespace

const char* PortTypeName(PortType type) {
  switch (type) {
    case PortType::kBool: return "bool";
    case PortType::kInt: return "int";
    case PortType::kInt64: return "int64_t";
    case PortType::kDouble: return "double";
    case PortType::kString: return "std::string";
    case PortType::kDoubleVector: return "std::vector<double>";
    case PortType::kCustom: return "custom";
  }
  return "?";
}

const char* PortDirectionName(PortDirection direction) {
  switch (direction) {
    case PortDirection::kInput: return "input";
    case PortDirection::kOutput: return "output";
    case PortDirection::kInOut: return "inout";
  }
  return "?";
}

PortValue DefaultPortValue(PortType type) {
  switch (type) {
    case PortType::kBool: return PortValue(false);
    case PortType::kInt: return PortValue(std::in_place_type<int>, 0);
    case PortType::kInt64: return PortValue(std::in_place_type<int64_t>, 0);
    case PortType::kDouble: return PortValue(0.0);
    case PortType::kString: return PortValue(std::string());
    case PortType::kDoubleVector: return PortValue(std::vector<double>());
    case PortType::kCustom: return PortValue(CustomValue());
  }
  return PortValue(false);
}

std::string ValueType::name() const {
  if (type == PortType::kCustom) return custom != nullptr ? custom->name() : "custom";
  return PortTypeName(type);
}

ValueType ValueTypeOfValue(const PortValue& v) {
  if (const auto* c = std::get_if<CustomValue>(&v)) return ValueType{PortType::kCustom, c->type()};
  return ValueType{TypeOf(v), nullptr};
}

PortValue DefaultValue(const ValueType& type) {
  if (type.type == PortType::kCustom && type.custom != nullptr) {
    return PortValue(CustomValue(type.custom));
  }
  return DefaultPortValue(type.type);
}

StatusOr<PortValue> ParsePortValue(const ValueType& type, std::string_view text,
                                   const EnumTable* enums) {
  if (type.type != PortType::kCustom) return ParsePortValue(type.type, text);
  if (type.custom == nullptr) return InternalError("a custom port type without its CustomType");
  CustomValue v(type.custom);
  BTRL_RETURN_IF_ERROR(type.custom->Parse(text, enums, v.get()));
  return PortValue(std::move(v));
}

namespace internal {

std::string_view TrimBlanks(std::string_view s) { return Trim(s); }

StatusOr<std::string_view> NextListElement(std::string_view* rest, bool* done) {
  const size_t semi = rest->find(';');
  std::string_view part = rest->substr(0, semi);
  if (semi == std::string_view::npos) {
    *done = true;
    *rest = {};
  } else {
    rest->remove_prefix(semi + 1);
  }
  return part;
}

Status EnumParseError(std::string_view text, const std::string& type_name) {
  return InvalidArgumentError("expected an enum name registered with RegisterScriptingEnums, or "
                              "an integer (" + type_name + "), got " + Quoted(text));
}

}  // namespace internal

StatusOr<PortValue> ParsePortValue(PortType type, std::string_view text) {
  switch (type) {
    case PortType::kBool: return ParseBool(text);
    case PortType::kInt: return ParseInteger<int>(text, "int");
    case PortType::kInt64: return ParseInteger<int64_t>(text, "int64_t");
    case PortType::kDouble: {
      BTRL_ASSIGN_OR_RETURN(double v, ParseDouble(text));
      return PortValue(v);
    }
    case PortType::kString: return PortValue(std::string(text));
    case PortType::kDoubleVector: return ParseDoubleVector(text);
    case PortType::kCustom: break;
  }
  return InternalError("ParsePortValue(PortType) needs a native type; a custom type needs its "
                       "ValueType");
}

std::string FormatPortValue(const PortValue& value) {
  switch (TypeOf(value)) {
    case PortType::kBool: return std::get<bool>(value) ? "true" : "false";
    case PortType::kInt: return std::to_string(std::get<int>(value));
    case PortType::kInt64: return std::to_string(std::get<int64_t>(value));
    case PortType::kDouble: return FormatDouble(std::get<double>(value));
    case PortType::kString: return std::get<std::string>(value);
    case PortType::kDoubleVector: {
      std::string out;
      for (double d : std::get<std::vector<double>>(value)) {
        if (!out.empty()) out += ';';
        out += FormatDouble(d);
      }
      return out;
    }
    case PortType::kCustom: {
      const CustomValue& c = std::get<CustomValue>(value);
      return c.get() != nullptr ? c.type()->Format(c.get()) : std::string();
    }
  }
  return {};
}

Status ValidatePortList(const PortList& ports) {
  std::set<std::string_view> seen;
  for (const PortInfo& p : ports) {
    if (!IsIdentifier(p.name()) || p.name() == "name" || p.name() == "ID") {
      return InvalidArgumentError("invalid port name \"" + p.name() +
                                  "\": expected an identifier other than name and ID");
    }
    if (!seen.insert(p.name()).second) {
      return InvalidArgumentError("port \"" + p.name() + "\" is declared twice");
    }
    if (p.default_text() != nullptr &&
        (p.direction() != PortDirection::kInput || p.default_value() != nullptr)) {
      return InvalidArgumentError("port \"" + p.name() +
                                  "\": only input ports may have a default, and only one");
    }
    if (p.default_value() != nullptr &&
        (p.direction() != PortDirection::kInput ||
         !(ValueTypeOfValue(*p.default_value()) == p.value_type()))) {
      return InvalidArgumentError("port \"" + p.name() +
                                  "\": only input ports may have a default, of the port's type");
    }
  }
  return Status::Ok();
}

}  // namespace btrl::bt
