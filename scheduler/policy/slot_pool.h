// SlotPool: the learner slots of a sweep, kept incrementally. It knows which learners exist, the
// host each runs on, how many slots each offers and which runs each hosts, and picks the slot for
// the next run by one rule (most free slots first, ties to the smallest learner id), so load
// spreads evenly and a learner that comes back, having every slot free, is filled first.
//
// A run whose training is over only waits for its evaluations (inference, no gradient steps): it
// stays hosted on its learner but gives its slot back (Relieve), so the slot takes the next run.
//
// Cost: Acquire, Release, Relieve and AddLearner are O(log L) in the number of learners; removing a learner
// or a host is O(log L + the runs it hosted). Nothing scans the cluster.
//
// Thread safety: none; the scheduler's loop owns it.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/common/status.h"

namespace btrl::scheduler {

class SlotPool {
 public:
  // A learner with `slots` slots on `host`. InvalidArgument for an empty id or host or slots < 1;
  // AlreadyExists if a learner with this id is present (remove it first when it restarted).
  Status AddLearner(const std::string& id, const std::string& host, int slots);
  // Removes a learner (it went away); returns the runs it hosted (relieved ones too), ascending.
  // Empty if unknown.
  std::vector<int64_t> RemoveLearner(const std::string& id);
  // Removes every learner on `host`; returns the runs they hosted, ascending.
  std::vector<int64_t> RemoveHost(const std::string& host);

  // Puts `run` on the learner with the most free slots and returns its id; nullopt when every slot
  // is taken. A run already hosted is a caller bug (dies).
  std::optional<std::string> Acquire(int64_t run);
  // Takes `run` off its learner (it finished or moves), freeing its slot if it still holds one;
  // false if it is not hosted.
  bool Release(int64_t run);
  // `run` stays on its learner without holding a slot; false if it is not hosted or holds none.
  bool Relieve(int64_t run);

  // The learner hosting `run`, or nullptr.
  const std::string* LearnerOf(int64_t run) const;
  // The host of learner `id`, or nullptr if there is no such learner.
  const std::string* HostOf(const std::string& id) const;
  bool HasLearner(const std::string& id) const { return learners_.contains(id); }

  size_t learners() const { return learners_.size(); }
  int total_slots() const { return total_slots_; }
  int free_slots() const { return total_slots_ - holding_; }
  size_t hosted() const { return run_learner_.size(); }  // relieved runs included
  int holding() const { return holding_; }              // runs holding a slot

  // Bytes held by the pool (an estimate from element and node sizes).
  size_t ApproxBytes() const;

 private:
  struct Learner {
    std::string host;
    int slots = 0;
    std::set<int64_t> runs;      // holding a slot
    std::set<int64_t> relieved;  // hosted, holding none
  };
  int FreeOf(const Learner& l) const { return l.slots - static_cast<int>(l.runs.size()); }

  std::map<std::string, Learner> learners_;
  std::map<std::string, std::set<std::string>> by_host_;
  // (-free slots, id) of every learner with a free slot: begin() is the next slot to fill.
  std::set<std::pair<int, std::string>> free_;
  std::unordered_map<int64_t, std::string> run_learner_;
  int total_slots_ = 0, holding_ = 0;
};

}  // namespace btrl::scheduler
