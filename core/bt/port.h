// Ports: the named, typed inputs and outputs a node type declares in its static ProvidedPorts(),
// and the conversion of XML attribute text to those types (BT.CPP's convertFromString, for the
// closed set of value types btrl supports: bool, int, int64_t, double, std::string and
// std::vector<double>, the last written "1.0;0.05").
//
// Thread safety: values; a PortList is immutable once a Factory holds it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "core/common/status.h"

namespace btrl::bt {

// The value types a port may have. The order matches PortValue's alternatives.
enum class PortType : uint8_t { kBool, kInt, kInt64, kDouble, kString, kDoubleVector };

// A port value of any supported type; index() == static_cast<size_t>(PortType).
using PortValue = std::variant<bool, int, int64_t, double, std::string, std::vector<double>>;

// The type name as BT.CPP / Groot print it: "bool", "int", "int64_t", "double", "std::string",
// "std::vector<double>".
const char* PortTypeName(PortType type);

inline PortType TypeOf(const PortValue& v) { return static_cast<PortType>(v.index()); }

// A default-constructed value of the given type (false, 0, 0.0, "", {}).
PortValue DefaultPortValue(PortType type);

// PortTypeOf<T>::value: the PortType of a C++ type; only the supported types have one.
template <class T>
struct PortTypeOf;
template <> struct PortTypeOf<bool> { static constexpr PortType value = PortType::kBool; };
template <> struct PortTypeOf<int> { static constexpr PortType value = PortType::kInt; };
template <> struct PortTypeOf<int64_t> { static constexpr PortType value = PortType::kInt64; };
template <> struct PortTypeOf<double> { static constexpr PortType value = PortType::kDouble; };
template <> struct PortTypeOf<std::string> { static constexpr PortType value = PortType::kString; };
template <>
struct PortTypeOf<std::vector<double>> {
  static constexpr PortType value = PortType::kDoubleVector;
};

template <class T>
concept PortValueType = requires { PortTypeOf<T>::value; };

enum class PortDirection : uint8_t { kInput, kOutput, kInOut };

const char* PortDirectionName(PortDirection direction);  // "input", "output", "inout"

// One declared port. Only input ports may have a default, used when the XML does not set the port.
class PortInfo {
 public:
  PortInfo(std::string name, PortDirection direction, PortType type, std::string description,
           std::optional<PortValue> default_value = std::nullopt)
      : name_(std::move(name)),
        direction_(direction),
        type_(type),
        description_(std::move(description)),
        default_value_(std::move(default_value)) {}

  const std::string& name() const { return name_; }
  PortDirection direction() const { return direction_; }
  PortType type() const { return type_; }
  const std::string& description() const { return description_; }
  // nullptr when the port has no default.
  const PortValue* default_value() const {
    return default_value_ ? &*default_value_ : nullptr;
  }
  bool reads() const { return direction_ != PortDirection::kOutput; }
  bool writes() const { return direction_ != PortDirection::kInput; }

 private:
  std::string name_;
  PortDirection direction_;
  PortType type_;
  std::string description_;
  std::optional<PortValue> default_value_;
};

using PortList = std::vector<PortInfo>;

// Declarations for ProvidedPorts(), as in BT.CPP:
//   InputPort<double>("dx", "relative x motion [m]")        required input
//   InputPort<double>("speed", 0.1, "default 0.1")          input with a default
//   OutputPort<double>("x_contact", "x at contact [m]")     output (may be left unconnected)
//   BidirectionalPort<int>("counter", "read and written")   must be a blackboard reference
template <PortValueType T>
PortInfo InputPort(std::string name, std::string description = {}) {
  return PortInfo(std::move(name), PortDirection::kInput, PortTypeOf<T>::value,
                  std::move(description));
}

template <PortValueType T>
PortInfo InputPort(std::string name, const T& default_value, std::string description) {
  return PortInfo(std::move(name), PortDirection::kInput, PortTypeOf<T>::value,
                  std::move(description), PortValue(std::in_place_type<T>, default_value));
}

template <PortValueType T>
PortInfo OutputPort(std::string name, std::string description = {}) {
  return PortInfo(std::move(name), PortDirection::kOutput, PortTypeOf<T>::value,
                  std::move(description));
}

template <PortValueType T>
PortInfo BidirectionalPort(std::string name, std::string description = {}) {
  return PortInfo(std::move(name), PortDirection::kInOut, PortTypeOf<T>::value,
                  std::move(description));
}

// Converts attribute text to a value of `type`. Surrounding blanks are ignored for every type but
// std::string. bool accepts true/false/1/0 (also True/TRUE/False/FALSE); numbers must be complete
// (no trailing characters) and doubles must not be NaN; a vector is ';'-separated doubles ("" is
// the empty vector). On failure the message says what was expected, e.g.
// `expected a number (double), got "abc"`, without file or port context (the caller adds it).
StatusOr<PortValue> ParsePortValue(PortType type, std::string_view text);

// The inverse of ParsePortValue, as written in XML (doubles with enough digits to round-trip).
std::string FormatPortValue(const PortValue& value);

// Checks a ProvidedPorts() list: names are identifiers ([A-Za-z][A-Za-z0-9_]*), unique, and not
// the reserved "name" / "ID"; defaults match the port type.
Status ValidatePortList(const PortList& ports);

}  // namespace btrl::bt
