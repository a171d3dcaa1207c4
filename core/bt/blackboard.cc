#include "core/bt/blackboard.h"

#include <algorithm>

namespace btrl::bt {
namespace {

using Entry = std::pair<std::string, internal::Slot*>;

bool KeyLess(const Entry& e, std::string_view key) { return e.first < key; }

}  // namespace

void Blackboard::AddTreeEntry(std::string key, internal::Slot* slot) {
  auto it = std::lower_bound(entries_.begin(), entries_.end(), key, KeyLess);
  entries_.insert(it, Entry(std::move(key), slot));
}

const internal::Slot* Blackboard::Find(std::string_view key) const {
  auto it = std::lower_bound(entries_.begin(), entries_.end(), key, KeyLess);
  if (it == entries_.end() || it->first != key) return nullptr;
  return it->second;
}

internal::Slot* Blackboard::FindOrAdd(std::string_view key, const ValueType& type) {
  auto it = std::lower_bound(entries_.begin(), entries_.end(), key, KeyLess);
  if (it != entries_.end() && it->first == key) {
    internal::Slot* slot = it->second;
    if (ValueTypeOfValue(slot->value) == type) return slot;
    if (!slot->dynamic) return nullptr;
    slot->value = DefaultValue(type);
    return slot;
  }
  extra_.push_back(internal::Slot{DefaultValue(type), false});
  entries_.insert(it, Entry(std::string(key), &extra_.back()));
  return &extra_.back();
}

Status Blackboard::EntryTypeError(std::string_view key, const ValueType& wanted) const {
  const internal::Slot* slot = Find(key);
  return InvalidArgumentError("blackboard entry '" + std::string(key) + "' has type " +
                              ValueTypeOfValue(slot->value).name() + ", not " + wanted.name());
}

Status Blackboard::CheckGet(std::string_view key, const ValueType& wanted) const {
  const internal::Slot* slot = Find(key);
  if (slot == nullptr) return NotFoundError("no blackboard entry '" + std::string(key) + "'");
  if (!(ValueTypeOfValue(slot->value) == wanted)) return EntryTypeError(key, wanted);
  if (!slot->set) {
    return FailedPreconditionError("blackboard entry '" + std::string(key) + "' is not set");
  }
  return Status::Ok();
}

Status Blackboard::SetFromString(std::string_view key, std::string_view text) {
  const internal::Slot* existing = Find(key);
  const ValueType type = existing ? ValueTypeOfValue(existing->value) : ValueType{};
  auto value = ParsePortValue(type, text);
  if (!value.ok()) {
    return InvalidArgumentError("blackboard entry '" + std::string(key) + "': " +
                                value.status().message());
  }
  internal::Slot* slot = FindOrAdd(key, type);
  slot->value = std::move(value).value();  // same alternative: the value's address is kept
  slot->set = true;
  ++slot->seq;
  return Status::Ok();
}

bool Blackboard::IsSet(std::string_view key) const {
  const internal::Slot* slot = Find(key);
  return slot != nullptr && slot->set;
}

std::optional<PortType> Blackboard::EntryType(std::string_view key) const {
  const internal::Slot* slot = Find(key);
  if (slot == nullptr) return std::nullopt;
  return TypeOf(slot->value);
}

std::vector<std::string> Blackboard::Keys() const {
  std::vector<std::string> keys;
  keys.reserve(entries_.size());
  for (const Entry& e : entries_) keys.push_back(e.first);
  return keys;
}

void Blackboard::UnsetAll() {
  for (Entry& e : entries_) e.second->set = false;
}

}  // namespace btrl::bt
