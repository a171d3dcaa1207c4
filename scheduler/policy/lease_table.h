// LeaseTable: the workers of a sweep and the episodes they run. It knows which workers exist, the
// host each runs on, which are idle, and every lease (one work item of one run's placement, out on
// one worker). A worker holds at most one lease; granting picks the worker idle longest, so work
// spreads over hosts. Losing a worker or a host returns its leases so the caller can hand their
// items out again; ending a run's placement returns that run's leases so the caller can cancel them.
//
// Cost: granting and ending a lease are O(1) amortised; removing a host is O(its workers); ending a
// run's leases is O(its leases). Nothing scans the cluster.
//
// Thread safety: none; the scheduler's loop owns it.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/common/status.h"
#include "scheduler/policy/run_progress.h"

namespace btrl::scheduler {

struct Lease {
  uint64_t id = 0;         // unique in this table, never reused; 0 is never a lease
  int64_t run = 0;
  uint64_t run_epoch = 0;  // the run's placement the item belongs to
  WorkItem item;
  std::string worker;
};

class LeaseTable {
 public:
  // An idle worker on `host`. InvalidArgument for an empty id or host; AlreadyExists if a worker
  // with this id is present (remove it first when it restarted).
  Status AddWorker(const std::string& id, const std::string& host);
  // Removes a worker (it went away); returns its lease, if it held one (void now).
  std::vector<Lease> RemoveWorker(const std::string& id);
  // Removes every worker on `host`; returns their leases, by lease id.
  std::vector<Lease> RemoveHost(const std::string& host);

  bool HasIdle() const { return idle_count_ > 0; }
  // Leases `item` of `run` (placement `epoch`) to the worker idle longest. No idle worker is a
  // caller bug (dies).
  const Lease& Grant(int64_t run, uint64_t epoch, const WorkItem& item);
  // Ends a lease (its result came back, or it failed): the worker is idle again. nullopt for a lease
  // that is not out (a duplicate or stale summary).
  std::optional<Lease> End(uint64_t lease_id);
  // Ends every lease of `run`, by lease id; their workers are idle again.
  std::vector<Lease> EndRun(int64_t run);

  const Lease* Find(uint64_t lease_id) const;
  bool HasWorker(const std::string& id) const;
  // The host of a present worker, or nullptr.
  const std::string* HostOf(const std::string& id) const;

  size_t workers() const { return present_; }
  size_t idle() const { return idle_count_; }
  size_t leases() const { return leases_.size(); }
  // Leases out for `run`.
  size_t LeasesOf(int64_t run) const;

  // Bytes held by the table (an estimate from element and node sizes).
  size_t ApproxBytes() const;

 private:
  struct Worker {
    std::string id, host;
    bool present = false;
    uint64_t lease = 0;      // 0: idle (when present)
    uint64_t idle_mark = 0;  // matches the idle queue entry that is current
  };
  void MakeIdle(uint32_t w);
  std::optional<Lease> Drop(uint64_t lease_id);

  std::vector<Worker> workers_;                         // every worker ever seen, by index
  std::unordered_map<std::string, uint32_t> index_;     // worker id -> index
  std::unordered_map<std::string, std::vector<uint32_t>> by_host_;
  std::deque<std::pair<uint32_t, uint64_t>> idle_;      // (worker, mark); stale entries skipped
  size_t idle_count_ = 0, present_ = 0;
  uint64_t next_mark_ = 1, next_lease_ = 1;
  std::unordered_map<uint64_t, Lease> leases_;
  std::unordered_map<int64_t, std::vector<uint64_t>> by_run_;
};

}  // namespace btrl::scheduler
