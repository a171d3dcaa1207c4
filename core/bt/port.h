// Ports: the named, typed inputs and outputs a node type declares in its static ProvidedPorts(),
// and the conversion of XML attribute text to those types (BT.CPP's convertFromString).
//
// Native value types: bool, int, int64_t, double, std::string and std::vector<double> (written
// "1.0;0.05"). Any other type T is a custom port type (PortType::kCustom, held in a CustomValue)
// when one of these holds:
//   - the application specialises PortConverter<T> (BT.CPP's convertFromString<T>):
//       template <> struct btrl::bt::PortConverter<Pose2D> {
//         static StatusOr<Pose2D> FromString(std::string_view text);  // required
//         static std::string ToString(const Pose2D& p);               // optional (Groot, logs)
//       };
//   - T is an enum: the text is a name registered with Factory::RegisterScriptingEnum(s), or an
//     integer (BT.CPP's enum ports); scripts and Switch see the value as a number;
//   - T is std::vector<E> for a native or custom E other than double: ';'-separated elements
//     ("1;2;3", "a;b", "1,2;3,4" for a Pose2D converter that reads "x,y"); "" is the empty vector.
// T must be default-constructible and copyable.
//
// Thread safety: values; a PortList is immutable once a Factory holds it.
#pragma once

#include <cstdint>
#include <concepts>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <typeinfo>
#include <utility>
#include <variant>
#include <vector>

#include "core/bt/custom_value.h"
#include "core/common/status.h"

namespace btrl::bt {

// The value types a port may have. The order matches PortValue's alternatives.
enum class PortType : uint8_t { kBool, kInt, kInt64, kDouble, kString, kDoubleVector, kCustom };

// A port value of any supported type; index() == static_cast<size_t>(PortType).
using PortValue =
    std::variant<bool, int, int64_t, double, std::string, std::vector<double>, CustomValue>;

// The type name as BT.CPP / Groot print it: "bool", "int", "int64_t", "double", "std::string",
// "std::vector<double>"; "custom" for kCustom (ValueType::name() has the C++ type's name).
const char* PortTypeName(PortType type);

inline PortType TypeOf(const PortValue& v) { return static_cast<PortType>(v.index()); }

// A port's or an entry's full type: the PortType and, for kCustom, which C++ type.
struct ValueType {
  PortType type = PortType::kString;
  const CustomType* custom = nullptr;  // kCustom only

  bool operator==(const ValueType& o) const {
    return type == o.type && (type != PortType::kCustom || SameCustomType(custom, o.custom));
  }
  std::string name() const;
};

ValueType ValueTypeOfValue(const PortValue& v);

// A default-constructed value of the given type (false, 0, 0.0, "", {}, T{}).
PortValue DefaultPortValue(PortType type);  // not for kCustom
PortValue DefaultValue(const ValueType& type);

namespace internal {
std::string DemangledName(const std::type_info& type);
}  // namespace internal

// Specialise for an application type to make it a port type (see above).
template <class T>
struct PortConverter;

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

namespace internal {

template <class T>
struct IsVector : std::false_type {};
template <class E, class A>
struct IsVector<std::vector<E, A>> : std::true_type {
  using Element = E;
};

template <class T>
concept HasPortConverter = requires(std::string_view s) {
  { PortConverter<T>::FromString(s) } -> std::convertible_to<StatusOr<T>>;
};

template <class T>
constexpr bool IsCustomPortType() {
  if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, int> || std::is_same_v<T, int64_t> ||
                std::is_same_v<T, double> || std::is_same_v<T, std::string> ||
                std::is_same_v<T, std::vector<double>>) {
    return false;
  } else if constexpr (!std::is_default_constructible_v<T> || !std::is_copy_assignable_v<T>) {
    return false;
  } else if constexpr (HasPortConverter<T> || std::is_enum_v<T>) {
    return true;
  } else if constexpr (IsVector<T>::value) {
    using E = typename IsVector<T>::Element;
    return std::is_same_v<E, bool> || std::is_same_v<E, int> || std::is_same_v<E, int64_t> ||
           std::is_same_v<E, std::string> || IsCustomPortType<E>();
  } else {
    return false;
  }
}

}  // namespace internal

template <class T>
  requires(internal::IsCustomPortType<T>())
struct PortTypeOf<T> {
  static constexpr PortType value = PortType::kCustom;
};

template <class T>
concept PortValueType = requires { PortTypeOf<T>::value; };

// The CustomType of T (one per type), or nullptr for a native type.
template <PortValueType T>
const CustomType* CustomTypeFor();

template <PortValueType T>
ValueType ValueTypeOf() {
  return ValueType{PortTypeOf<T>::value, CustomTypeFor<T>()};
}

// A PortValue holding v.
template <PortValueType T>
PortValue MakePortValue(const T& v);

// The T inside a PortValue known to hold a T (ValueTypeOfValue(v) == ValueTypeOf<T>()).
template <PortValueType T>
T* ValuePointer(PortValue& v) {
  if constexpr (PortTypeOf<T>::value == PortType::kCustom) {
    return static_cast<T*>(std::get<CustomValue>(v).get());
  } else {
    return &std::get<T>(v);
  }
}
template <PortValueType T>
const T* ValuePointer(const PortValue& v) {
  return ValuePointer<T>(const_cast<PortValue&>(v));
}

enum class PortDirection : uint8_t { kInput, kOutput, kInOut };

const char* PortDirectionName(PortDirection direction);  // "input", "output", "inout"

// One declared port. Only input ports may have a default, used when the XML does not set the port.
class PortInfo {
 public:
  PortInfo(std::string name, PortDirection direction, PortType type, std::string description,
           std::optional<PortValue> default_value = std::nullopt,
           const CustomType* custom = nullptr)
      : name_(std::move(name)),
        direction_(direction),
        type_(type),
        custom_(custom),
        description_(std::move(description)),
        default_value_(std::move(default_value)) {}

  const std::string& name() const { return name_; }
  PortDirection direction() const { return direction_; }
  PortType type() const { return type_; }
  // The full type (with the custom C++ type) and its name ("double", "Pose2D").
  ValueType value_type() const { return ValueType{type_, custom_}; }
  std::string type_name() const { return value_type().name(); }
  const std::string& description() const { return description_; }
  // nullptr when the port has no default.
  const PortValue* default_value() const {
    return default_value_ ? &*default_value_ : nullptr;
  }
  // A default given as XML text (BT.CPP's InputPort<T>(name, "text", description)), bound as if
  // the XML wrote it: "{key}" reads blackboard entry key, "{=}" the entry named like the port, any
  // other text is converted to the port's type when the tree loads. nullptr when there is none.
  const std::string* default_text() const { return default_text_ ? &*default_text_ : nullptr; }
  PortInfo& set_default_text(std::string text) {
    default_text_ = std::move(text);
    return *this;
  }
  bool reads() const { return direction_ != PortDirection::kOutput; }
  bool writes() const { return direction_ != PortDirection::kInput; }

 private:
  std::string name_;
  PortDirection direction_;
  PortType type_;
  const CustomType* custom_;
  std::string description_;
  std::optional<PortValue> default_value_;
  std::optional<std::string> default_text_;
};

using PortList = std::vector<PortInfo>;

// Declarations for ProvidedPorts(), as in BT.CPP:
//   InputPort<double>("dx", "relative x motion [m]")        required input
//   InputPort<double>("speed", 0.1, "default 0.1")          input with a default
//   InputPort<Pose>("goal", "{goal}", "default: entry goal") input with a default as XML text
//   OutputPort<double>("x_contact", "x at contact [m]")     output (may be left unconnected)
//   BidirectionalPort<int>("counter", "read and written")   must be a blackboard reference
template <PortValueType T>
PortInfo InputPort(std::string name, std::string description = {}) {
  return PortInfo(std::move(name), PortDirection::kInput, PortTypeOf<T>::value,
                  std::move(description), std::nullopt, CustomTypeFor<T>());
}

template <PortValueType T>
PortInfo InputPort(std::string name, const T& default_value, std::string description) {
  return PortInfo(std::move(name), PortDirection::kInput, PortTypeOf<T>::value,
                  std::move(description), MakePortValue<T>(default_value), CustomTypeFor<T>());
}

// The default as text (a string literal): "{key}" / "{=}" name a blackboard entry, other text is
// converted like an attribute ("5,6" for a custom type, "FAST" for an enum), as in BT.CPP.
template <PortValueType T, size_t N>
PortInfo InputPort(std::string name, const char (&default_text)[N], std::string description) {
  PortInfo p(std::move(name), PortDirection::kInput, PortTypeOf<T>::value, std::move(description),
             std::nullopt, CustomTypeFor<T>());
  p.set_default_text(default_text);
  return p;
}

template <PortValueType T>
PortInfo OutputPort(std::string name, std::string description = {}) {
  return PortInfo(std::move(name), PortDirection::kOutput, PortTypeOf<T>::value,
                  std::move(description), std::nullopt, CustomTypeFor<T>());
}

template <PortValueType T>
PortInfo BidirectionalPort(std::string name, std::string description = {}) {
  return PortInfo(std::move(name), PortDirection::kInOut, PortTypeOf<T>::value,
                  std::move(description), std::nullopt, CustomTypeFor<T>());
}

// Converts attribute text to a value of `type`. Surrounding blanks are ignored for every type but
// std::string. bool accepts true/false/1/0 (also True/TRUE/False/FALSE); numbers must be complete
// (no trailing characters) and doubles must not be NaN; a vector is ';'-separated doubles ("" is
// the empty vector). On failure the message says what was expected, e.g.
// `expected a number (double), got "abc"`, without file or port context (the caller adds it).
StatusOr<PortValue> ParsePortValue(PortType type, std::string_view text);  // native types
// Any type; `enums` names the values enum ports accept (may be null: integers only).
StatusOr<PortValue> ParsePortValue(const ValueType& type, std::string_view text,
                                   const EnumTable* enums = nullptr);

// The inverse of ParsePortValue, as written in XML (doubles with enough digits to round-trip).
std::string FormatPortValue(const PortValue& value);

// Checks a ProvidedPorts() list: names are identifiers ([A-Za-z][A-Za-z0-9_]*), unique, and not
// the reserved "name" / "ID"; defaults match the port type.
Status ValidatePortList(const PortList& ports);

// ---------------------------------------------------------------------------------------------
// Implementation of the custom port types.

namespace internal {

StatusOr<std::string_view> NextListElement(std::string_view* rest, bool* done);
Status EnumParseError(std::string_view text, const std::string& type_name);
std::string_view TrimBlanks(std::string_view s);

// One element of a vector port, native or custom.
template <class E>
Status ParseElement(std::string_view text, const EnumTable* enums, E* out) {
  if constexpr (PortTypeOf<E>::value == PortType::kCustom) {
    return CustomTypeFor<E>()->Parse(text, enums, out);
  } else {
    BTRL_ASSIGN_OR_RETURN(PortValue v, ParsePortValue(PortTypeOf<E>::value, text));
    *out = std::get<E>(std::move(v));
    return Status::Ok();
  }
}

template <class E>
std::string FormatElement(const E& e) {
  if constexpr (PortTypeOf<E>::value == PortType::kCustom) {
    return CustomTypeFor<E>()->Format(&e);
  } else {
    return FormatPortValue(PortValue(std::in_place_type<E>, e));
  }
}

template <class T>
std::string CustomTypeName() {
  if constexpr (IsVector<T>::value) {
    using E = typename IsVector<T>::Element;
    return "std::vector<" + ValueTypeOf<E>().name() + ">";
  } else {
    return DemangledName(typeid(T));
  }
}

// operator== is usable (std::vector declares one for every element type: look at the element).
template <class T>
constexpr bool Comparable() {
  if constexpr (IsVector<T>::value) {
    return Comparable<typename IsVector<T>::Element>();
  } else {
    return std::equality_comparable<T>;
  }
}

template <class T>
class CustomTypeImpl final : public CustomType {
 public:
  CustomTypeImpl() : CustomType(CustomTypeName<T>(), typeid(T)) {}

  void* New() const override { return new T(); }
  void* Clone(const void* v) const override { return new T(*static_cast<const T*>(v)); }
  void Assign(void* dst, const void* src) const override {
    *static_cast<T*>(dst) = *static_cast<const T*>(src);
  }
  void Delete(void* v) const override { delete static_cast<T*>(v); }

  Status Parse(std::string_view text, const EnumTable* enums, void* out) const override {
    T* value = static_cast<T*>(out);
    if constexpr (HasPortConverter<T>) {
      StatusOr<T> v = PortConverter<T>::FromString(text);
      if (!v.ok()) return v.status();
      *value = std::move(v).value();
      return Status::Ok();
    } else if constexpr (std::is_enum_v<T>) {
      const std::string_view t = TrimBlanks(text);
      if (enums != nullptr) {
        if (auto it = enums->find(t); it != enums->end()) {
          *value = static_cast<T>(it->second);
          return Status::Ok();
        }
      }
      auto i = ParsePortValue(PortType::kInt64, t);
      if (!i.ok()) return EnumParseError(text, name());
      *value = static_cast<T>(std::get<int64_t>(*i));
      return Status::Ok();
    } else {
      using E = typename IsVector<T>::Element;
      T items;
      if (!TrimBlanks(text).empty()) {
        std::string_view rest = text;
        bool done = false;
        while (!done) {
          BTRL_ASSIGN_OR_RETURN(std::string_view part, NextListElement(&rest, &done));
          E e{};
          const Status s = ParseElement<E>(part, enums, &e);
          if (!s.ok()) {
            return InvalidArgumentError("expected ';'-separated " + ValueTypeOf<E>().name() +
                                        " (" + name() + "), element " + std::to_string(items.size()) +
                                        " \"" + std::string(part) + "\": " + s.message());
          }
          items.push_back(std::move(e));
        }
      }
      *value = std::move(items);
      return Status::Ok();
    }
  }

  std::string Format(const void* v) const override {
    const T& value = *static_cast<const T*>(v);
    if constexpr (HasPortConverter<T>) {
      if constexpr (requires { { PortConverter<T>::ToString(value) } -> std::convertible_to<std::string>; }) {
        return PortConverter<T>::ToString(value);
      } else {
        return {};
      }
    } else if constexpr (std::is_enum_v<T>) {
      return std::to_string(static_cast<int64_t>(value));
    } else {
      std::string out;
      bool first = true;
      for (const auto& e : value) {
        if (!first) out += ';';
        first = false;
        out += FormatElement(static_cast<const typename IsVector<T>::Element&>(e));
      }
      return out;
    }
  }

  bool Equal(const void* a, const void* b) const override {
    if constexpr (Comparable<T>()) {
      return *static_cast<const T*>(a) == *static_cast<const T*>(b);
    } else {
      return Format(a) == Format(b);
    }
  }

  bool ToInteger(const void* v, int64_t* out) const override {
    if constexpr (std::is_enum_v<T>) {
      *out = static_cast<int64_t>(*static_cast<const T*>(v));
      return true;
    } else {
      return false;
    }
  }
  bool FromInteger(int64_t i, void* out) const override {
    if constexpr (std::is_enum_v<T>) {
      *static_cast<T*>(out) = static_cast<T>(i);
      return true;
    } else {
      return false;
    }
  }
};

}  // namespace internal

template <PortValueType T>
const CustomType* CustomTypeFor() {
  if constexpr (PortTypeOf<T>::value == PortType::kCustom) {
    static const internal::CustomTypeImpl<T> kType;
    return &kType;
  } else {
    return nullptr;
  }
}

template <PortValueType T>
PortValue MakePortValue(const T& v) {
  if constexpr (PortTypeOf<T>::value == PortType::kCustom) {
    CustomValue c(CustomTypeFor<T>());
    *static_cast<T*>(c.get()) = v;
    return PortValue(std::move(c));
  } else {
    return PortValue(std::in_place_type<T>, v);
  }
}

}  // namespace btrl::bt
