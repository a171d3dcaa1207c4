// Blackboard: the root blackboard of one TreeInstance, where the caller seeds a tree's inputs
// (`bb.Set<double>("goal_x", 1.0)`) and reads its outputs by key.
//
// Every entry that a port of the main tree uses (directly, or through SubTree remapping) exists
// from instantiation on, with the type the ports agreed on at load time, and starts unset. Set() on
// such an entry must use that type. Entries only scripts and the blackboard built-ins (Script,
// SetBlackboard, ...) use take any type (Set<T> retypes them, as in BT.CPP). Set() on a key no node
// uses creates an entry of the given type, so a caller may keep its own values next to the tree's.
// SubTrees' isolated blackboards are not reachable from here, as in BT.CPP.
//
// Thread safety: like its TreeInstance (one thread at a time). Pointers returned by TryGet stay
// valid for the instance's lifetime; the pointed-to value changes when the tree writes the entry.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/bt/port.h"
#include "core/common/status.h"

namespace btrl::bt {

namespace internal {

class Executor;

// One typed blackboard entry; the variant's alternative never changes after creation, so pointers
// to the value stay valid.
struct Slot {
  PortValue value;
  bool set = false;
  uint32_t seq = 0;  // incremented by every write (WasEntryUpdated, SkipUnlessUpdated, ...)
  // No port is bound to it (only scripts and the blackboard built-ins use it), so its type may
  // change: Set<T> and := give it the written value's type, as BT.CPP's untyped entries.
  bool dynamic = false;
};

}  // namespace internal

class Blackboard {
 public:
  Blackboard(const Blackboard&) = delete;
  Blackboard& operator=(const Blackboard&) = delete;

  // Fails (changing nothing) when the entry exists with another type.
  template <PortValueType T>
  Status Set(std::string_view key, T value) {
    internal::Slot* slot = FindOrAdd(key, ValueTypeOf<T>());
    if (slot == nullptr) return EntryTypeError(key, ValueTypeOf<T>());
    *ValuePointer<T>(slot->value) = std::move(value);
    slot->set = true;
    ++slot->seq;
    return Status::Ok();
  }

  // Converts `text` to the entry's type (see ParsePortValue; enum entries take integers); a new
  // key gets a std::string entry.
  Status SetFromString(std::string_view key, std::string_view text);

  // The value, or nullptr when there is no such entry, it is unset, or it has another type.
  template <PortValueType T>
  const T* TryGet(std::string_view key) const {
    const internal::Slot* slot = Find(key);
    if (slot == nullptr || !slot->set || !(ValueTypeOfValue(slot->value) == ValueTypeOf<T>())) {
      return nullptr;
    }
    return ValuePointer<T>(slot->value);
  }

  // NotFound when there is no such entry, InvalidArgument for another type, FailedPrecondition
  // when it is unset.
  template <PortValueType T>
  StatusOr<T> Get(std::string_view key) const {
    BTRL_RETURN_IF_ERROR(CheckGet(key, ValueTypeOf<T>()));
    return *ValuePointer<T>(Find(key)->value);
  }

  bool Contains(std::string_view key) const { return Find(key) != nullptr; }
  bool IsSet(std::string_view key) const;
  std::optional<PortType> EntryType(std::string_view key) const;
  std::vector<std::string> Keys() const;  // sorted

  // Marks every entry unset (values are kept but unreadable through ports until set again).
  void UnsetAll();

 private:
  friend class internal::Executor;

  Blackboard() = default;
  // Registers one of the tree's slots (the executor does this once, in key order).
  void AddTreeEntry(std::string key, internal::Slot* slot);

  const internal::Slot* Find(std::string_view key) const;
  // The entry if it has `type`, a new entry if the key is unknown, nullptr on a type mismatch.
  internal::Slot* FindOrAdd(std::string_view key, const ValueType& type);
  Status EntryTypeError(std::string_view key, const ValueType& wanted) const;
  Status CheckGet(std::string_view key, const ValueType& wanted) const;

  std::vector<std::pair<std::string, internal::Slot*>> entries_;  // sorted by key
  std::deque<internal::Slot> extra_;  // entries no port uses (deque: stable addresses)
};

}  // namespace btrl::bt
