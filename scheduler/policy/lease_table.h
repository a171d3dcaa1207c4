// LeaseTable: the workers of a sweep and the episodes they run. It knows which workers exist, the
// host each runs on, the pools each serves, which are idle, and every lease (one work item of one
// run's placement, out on one worker). A worker holds at most one lease; granting an item of a pool
// picks the worker of that pool idle longest, so work spreads over hosts. Losing a worker or a host
// returns its leases so the caller can hand their items out again; ending a run's placement returns
// that run's leases so the caller can cancel them.
//
// Pools: which workers may run which work. The service names a pool by task: a simulation worker
// serves every simulated task it announces, a hardware worker only its robot's task, so a robot
// never gets a simulated episode and a simulated run never waits on a robot. A worker serves one
// or more pools; the default is the one pool "".
//
// Cost: granting and ending a lease are O(pools of the worker) amortised; removing a host is O(its
// workers); ending a run's leases is O(its leases). Nothing scans the cluster.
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
  uint64_t id = 0;         // unique in this table, never reused; 0 is never a lease (see id_salt)
  int64_t run = 0;
  uint64_t run_epoch = 0;  // the run's placement the item belongs to
  WorkItem item;
  std::string worker;
  double granted_at = 0;   // the caller's clock when it was granted
};

class LeaseTable {
 public:
  // Lease ids are 1, 2, 3, ... XOR `id_salt`: a salt with the low 32 bits 0 (the scheduler's
  // incarnation << 32) keeps ids of two scheduler incarnations apart and never makes a 0.
  explicit LeaseTable(uint64_t id_salt = 0) : salt_(id_salt) {}

  // A pool's index (made on first use); pools are never forgotten.
  uint32_t PoolId(const std::string& pool);
  const std::string& PoolName(uint32_t pool) const { return pools_.at(pool).name; }
  size_t pools() const { return pools_.size(); }

  // An idle worker on `host` serving `pools`. InvalidArgument for an empty id, host or pool list;
  // AlreadyExists if a worker with this id is present (remove it first when it restarted).
  Status AddWorker(const std::string& id, const std::string& host, const std::vector<std::string>& pools = {""});
  // Removes a worker (it went away); returns its lease, if it held one (void now).
  std::vector<Lease> RemoveWorker(const std::string& id);
  // Removes every worker on `host`; returns their leases, by lease id.
  std::vector<Lease> RemoveHost(const std::string& host);

  bool HasIdle() const { return idle_count_ > 0; }
  bool HasIdle(uint32_t pool) const { return pool < pools_.size() && pools_[pool].idle_count > 0; }
  // Leases `item` of `run` (placement `epoch`) to the worker of `pool` idle longest. No idle worker
  // in the pool is a caller bug (dies).
  const Lease& Grant(uint32_t pool, int64_t run, uint64_t epoch, const WorkItem& item, double now = 0);
  // The same in pool "" (which must exist).
  const Lease& Grant(int64_t run, uint64_t epoch, const WorkItem& item, double now = 0) {
    return Grant(PoolId(""), run, epoch, item, now);
  }
  // Ends a lease (its result came back, or it failed): the worker is idle again. nullopt for a lease
  // that is not out (a duplicate or stale summary).
  std::optional<Lease> End(uint64_t lease_id);
  // Ends every lease of `run`, by lease id; their workers are idle again.
  std::vector<Lease> EndRun(int64_t run);

  const Lease* Find(uint64_t lease_id) const;
  // The lease a present worker holds, or nullptr (idle or unknown).
  const Lease* LeaseOf(const std::string& worker) const;
  // The ids of the leases out for `run`, oldest first.
  std::vector<uint64_t> LeaseIdsOf(int64_t run) const;
  bool HasWorker(const std::string& id) const;
  // The host of a present worker, or nullptr.
  const std::string* HostOf(const std::string& id) const;

  size_t workers() const { return present_; }
  size_t idle() const { return idle_count_; }  // idle workers, whatever their pools
  size_t idle(uint32_t pool) const { return pool < pools_.size() ? pools_[pool].idle_count : 0; }
  // Idle-queue entries kept over all pools, stale ones included (bounded by a constant times the
  // idle workers' pool memberships plus a constant per pool).
  size_t idle_entries() const;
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
    uint64_t idle_mark = 0;  // matches the idle queue entries that are current (0: not idle)
    std::vector<uint32_t> pools;
  };
  struct Pool {
    std::string name;
    std::deque<std::pair<uint32_t, uint64_t>> idle;  // (worker, mark); stale entries skipped
    size_t idle_count = 0;                           // live entries: idle workers serving it
  };
  bool IsIdleEntry(uint32_t w, uint64_t mark) const {
    const Worker& wk = workers_[w];
    return wk.present && wk.lease == 0 && wk.idle_mark == mark;
  }
  void MakeIdle(uint32_t w);
  void TakeIdle(uint32_t w);  // an idle worker got a lease or went away
  std::optional<Lease> Drop(uint64_t lease_id);

  std::vector<Worker> workers_;                         // every worker ever seen, by index
  std::unordered_map<std::string, uint32_t> index_;     // worker id -> index
  std::unordered_map<std::string, std::vector<uint32_t>> by_host_;
  std::vector<Pool> pools_;
  std::unordered_map<std::string, uint32_t> pool_index_;
  size_t idle_count_ = 0, present_ = 0;
  uint64_t salt_ = 0, next_mark_ = 1, next_lease_ = 1;
  std::unordered_map<uint64_t, Lease> leases_;
  std::unordered_map<int64_t, std::vector<uint64_t>> by_run_;
};

}  // namespace btrl::scheduler
