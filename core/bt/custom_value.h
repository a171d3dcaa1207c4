// CustomType and CustomValue: how port and blackboard values of application types (BT.CPP's
// custom port types with a convertFromString specialisation, enum ports, vectors of any convertible
// element) travel through btrl's closed PortValue variant. A CustomType describes one C++ type
// (name, copy, text conversion); a CustomValue owns one value of it. Applications never implement
// CustomType themselves: they specialise PortConverter<T> (port.h) and use T in ports.
//
// Stability: assigning a CustomValue to one of the same type copies in place, so a pointer to the
// held object (what Input<T> / Output<T> handles keep) stays valid. Thread safety: values; a
// CustomType is immutable and shared by every value of its type.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <typeinfo>
#include <utility>

#include "core/common/status.h"

namespace btrl::bt {

// Names and values of the application's enums (Factory::RegisterScriptingEnum): scripts, enum
// ports and Switch cases read names through it.
using EnumTable = std::map<std::string, int, std::less<>>;

class CustomType {
 public:
  virtual ~CustomType() = default;
  CustomType(const CustomType&) = delete;
  CustomType& operator=(const CustomType&) = delete;

  // The C++ type's demangled name, as TreeNodesModel and messages show it.
  const std::string& name() const { return name_; }
  const std::type_info& type() const { return *type_; }

  virtual void* New() const = 0;  // a value-initialised T
  virtual void* Clone(const void* v) const = 0;
  virtual void Assign(void* dst, const void* src) const = 0;
  virtual void Delete(void* v) const = 0;
  // Text (an XML literal, a string from a script) to a value, written to *out. `enums` may be null.
  virtual Status Parse(std::string_view text, const EnumTable* enums, void* out) const = 0;
  virtual std::string Format(const void* v) const = 0;
  // T's operator== when it has one, else the same Format() text.
  virtual bool Equal(const void* a, const void* b) const = 0;
  // Enums only: the value as an integer and back (scripts and Switch see enums as numbers).
  virtual bool ToInteger(const void* v, int64_t* out) const { return false; }
  virtual bool FromInteger(int64_t i, void* out) const { return false; }

 protected:
  CustomType(std::string name, const std::type_info& type)
      : name_(std::move(name)), type_(&type) {}

 private:
  std::string name_;
  const std::type_info* type_;
};

// The same C++ type (pointer equality, else type_info equality).
inline bool SameCustomType(const CustomType* a, const CustomType* b) {
  return a == b || (a != nullptr && b != nullptr && a->type() == b->type());
}

class CustomValue {
 public:
  CustomValue() = default;  // no type, no value (only as a moved-from or placeholder state)
  explicit CustomValue(const CustomType* type) : type_(type), value_(type->New()) {}
  ~CustomValue() { Reset(); }

  CustomValue(const CustomValue& o)
      : type_(o.type_), value_(o.value_ != nullptr ? o.type_->Clone(o.value_) : nullptr) {}
  CustomValue(CustomValue&& o) noexcept : type_(o.type_), value_(std::exchange(o.value_, nullptr)) {}
  CustomValue& operator=(const CustomValue& o) {
    if (this == &o) return *this;
    if (value_ != nullptr && o.value_ != nullptr && SameCustomType(type_, o.type_)) {
      type_->Assign(value_, o.value_);  // in place: handles stay valid
      return *this;
    }
    Reset();
    type_ = o.type_;
    value_ = o.value_ != nullptr ? o.type_->Clone(o.value_) : nullptr;
    return *this;
  }
  CustomValue& operator=(CustomValue&& o) noexcept {
    if (this == &o) return *this;
    if (value_ != nullptr && o.value_ != nullptr && SameCustomType(type_, o.type_)) {
      type_->Assign(value_, o.value_);
      return *this;
    }
    Reset();
    type_ = o.type_;
    value_ = std::exchange(o.value_, nullptr);
    return *this;
  }

  // Same type and equal values (CustomType::Equal); two empty values are equal.
  friend bool operator==(const CustomValue& a, const CustomValue& b) {
    if (a.value_ == nullptr || b.value_ == nullptr) return a.value_ == b.value_;
    return SameCustomType(a.type_, b.type_) && a.type_->Equal(a.value_, b.value_);
  }

  const CustomType* type() const { return type_; }
  void* get() { return value_; }
  const void* get() const { return value_; }

 private:
  void Reset() {
    if (value_ != nullptr) type_->Delete(value_);
    value_ = nullptr;
  }

  const CustomType* type_ = nullptr;
  void* value_ = nullptr;
};

}  // namespace btrl::bt
