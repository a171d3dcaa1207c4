#include "scheduler/policy/lease_table.h"

#include <algorithm>

#include "core/common/logging.h"

namespace btrl::scheduler {

uint32_t LeaseTable::PoolId(const std::string& pool) {
  auto [it, inserted] = pool_index_.try_emplace(pool, static_cast<uint32_t>(pools_.size()));
  if (inserted) pools_.push_back(Pool{pool, {}, 0});
  return it->second;
}

Status LeaseTable::AddWorker(const std::string& id, const std::string& host, const std::vector<std::string>& pools) {
  if (id.empty()) return InvalidArgumentError("a worker needs an id");
  if (host.empty()) return InvalidArgumentError("worker '" + id + "' has no host");
  if (pools.empty()) return InvalidArgumentError("worker '" + id + "' serves no pool");
  auto [it, inserted] = index_.try_emplace(id, static_cast<uint32_t>(workers_.size()));
  if (inserted) {
    workers_.push_back(Worker{id, host});
  } else if (workers_[it->second].present) {
    return AlreadyExistsError("worker '" + id + "' is already present");
  }
  const uint32_t w = it->second;
  Worker& wk = workers_[w];
  std::vector<uint32_t>& on_host = by_host_[host];
  if (inserted || wk.host != host || std::find(on_host.begin(), on_host.end(), w) == on_host.end()) {
    on_host.push_back(w);
  }
  wk.host = host;
  wk.present = true;
  wk.lease = 0;
  wk.pools.clear();
  for (const std::string& p : pools) wk.pools.push_back(PoolId(p));
  std::sort(wk.pools.begin(), wk.pools.end());
  wk.pools.erase(std::unique(wk.pools.begin(), wk.pools.end()), wk.pools.end());
  ++present_;
  MakeIdle(w);
  return Status::Ok();
}

void LeaseTable::MakeIdle(uint32_t w) {
  Worker& wk = workers_[w];
  wk.idle_mark = next_mark_++;
  for (uint32_t p : wk.pools) {
    Pool& pool = pools_[p];
    pool.idle.push_back({w, wk.idle_mark});
    ++pool.idle_count;
    // A pool nobody takes from (no runs of its task) would keep every stale entry: drop them
    // once they outnumber the live ones. Amortised O(1) per entry.
    if (pool.idle.size() > 2 * pool.idle_count + 64) {
      std::erase_if(pool.idle, [&](const auto& e) { return !IsIdleEntry(e.first, e.second); });
    }
  }
  ++idle_count_;
}

void LeaseTable::TakeIdle(uint32_t w) {
  Worker& wk = workers_[w];
  for (uint32_t p : wk.pools) {
    Pool& pool = pools_[p];
    if (--pool.idle_count == 0) pool.idle.clear();  // every entry left is stale
  }
  wk.idle_mark = 0;  // its other entries go stale
  --idle_count_;
}

std::vector<Lease> LeaseTable::RemoveWorker(const std::string& id) {
  auto it = index_.find(id);
  if (it == index_.end() || !workers_[it->second].present) return {};
  Worker& wk = workers_[it->second];
  std::vector<Lease> out;
  if (wk.lease != 0) {
    const uint64_t l = wk.lease;
    wk.lease = 0;
    if (auto lease = Drop(l)) out.push_back(std::move(*lease));
  } else {
    TakeIdle(it->second);
  }
  wk.present = false;
  --present_;
  return out;
}

std::vector<Lease> LeaseTable::RemoveHost(const std::string& host) {
  auto h = by_host_.find(host);
  if (h == by_host_.end()) return {};
  std::vector<Lease> out;
  for (uint32_t w : h->second) {
    if (!workers_[w].present || workers_[w].host != host) continue;
    std::vector<Lease> l = RemoveWorker(workers_[w].id);
    out.insert(out.end(), l.begin(), l.end());
  }
  // Indices that moved to another host, or are gone, need not stay listed here.
  std::erase_if(h->second, [&](uint32_t w) { return workers_[w].host != host; });
  std::sort(out.begin(), out.end(), [](const Lease& a, const Lease& b) { return a.id < b.id; });
  return out;
}

const Lease& LeaseTable::Grant(uint32_t pool, int64_t run, uint64_t epoch, const WorkItem& item, double now) {
  BTRL_CHECK(HasIdle(pool)) << "Grant without an idle worker in pool " << pool;
  Pool& p = pools_[pool];
  while (true) {
    auto [w, mark] = p.idle.front();
    p.idle.pop_front();
    if (!IsIdleEntry(w, mark)) continue;  // stale entry
    TakeIdle(w);
    Worker& wk = workers_[w];
    const uint64_t id = (next_lease_++) ^ salt_;
    wk.lease = id;
    by_run_[run].push_back(id);
    return leases_[id] = Lease{id, run, epoch, item, wk.id, now};
  }
}

std::optional<Lease> LeaseTable::Drop(uint64_t lease_id) {
  auto it = leases_.find(lease_id);
  if (it == leases_.end()) return std::nullopt;
  Lease lease = std::move(it->second);
  leases_.erase(it);
  auto r = by_run_.find(lease.run);
  std::vector<uint64_t>& ids = r->second;
  ids.erase(std::find(ids.begin(), ids.end(), lease_id));
  if (ids.empty()) by_run_.erase(r);
  return lease;
}

std::optional<Lease> LeaseTable::End(uint64_t lease_id) {
  std::optional<Lease> lease = Drop(lease_id);
  if (!lease.has_value()) return std::nullopt;
  const uint32_t w = index_.at(lease->worker);
  if (workers_[w].present && workers_[w].lease == lease_id) {
    workers_[w].lease = 0;
    MakeIdle(w);
  }
  return lease;
}

std::vector<Lease> LeaseTable::EndRun(int64_t run) {
  auto r = by_run_.find(run);
  if (r == by_run_.end()) return {};
  std::vector<uint64_t> ids = r->second;
  std::sort(ids.begin(), ids.end());
  std::vector<Lease> out;
  for (uint64_t id : ids) {
    if (auto l = End(id)) out.push_back(std::move(*l));
  }
  return out;
}

const Lease* LeaseTable::Find(uint64_t lease_id) const {
  auto it = leases_.find(lease_id);
  return it == leases_.end() ? nullptr : &it->second;
}

const Lease* LeaseTable::LeaseOf(const std::string& worker) const {
  auto it = index_.find(worker);
  if (it == index_.end() || !workers_[it->second].present || workers_[it->second].lease == 0) return nullptr;
  return Find(workers_[it->second].lease);
}

std::vector<uint64_t> LeaseTable::LeaseIdsOf(int64_t run) const {
  auto r = by_run_.find(run);
  return r == by_run_.end() ? std::vector<uint64_t>{} : r->second;
}

size_t LeaseTable::idle_entries() const {
  size_t n = 0;
  for (const Pool& p : pools_) n += p.idle.size();
  return n;
}

bool LeaseTable::HasWorker(const std::string& id) const {
  auto it = index_.find(id);
  return it != index_.end() && workers_[it->second].present;
}

const std::string* LeaseTable::HostOf(const std::string& id) const {
  auto it = index_.find(id);
  return it == index_.end() || !workers_[it->second].present ? nullptr : &workers_[it->second].host;
}

size_t LeaseTable::LeasesOf(int64_t run) const {
  auto r = by_run_.find(run);
  return r == by_run_.end() ? 0 : r->second.size();
}

size_t LeaseTable::ApproxBytes() const {
  constexpr size_t kHashNode = 32;  // next pointer, cached hash, allocator header
  auto str = [](const std::string& s) { return s.capacity() > 15 ? s.capacity() + 1 : 0; };
  size_t n = sizeof(*this) + workers_.capacity() * sizeof(Worker);
  for (const Worker& w : workers_) n += str(w.id) + str(w.host) + w.pools.capacity() * sizeof(uint32_t);
  n += index_.size() * (kHashNode + sizeof(std::string) + sizeof(uint32_t)) + index_.bucket_count() * sizeof(void*);
  for (const auto& [h, v] : by_host_) n += kHashNode + sizeof(h) + sizeof(v) + v.capacity() * sizeof(uint32_t);
  n += by_host_.bucket_count() * sizeof(void*);
  for (const Pool& p : pools_) n += sizeof(p) + str(p.name) + p.idle.size() * sizeof(std::pair<uint32_t, uint64_t>);
  n += pool_index_.size() * (kHashNode + sizeof(std::string) + sizeof(uint32_t)) + pool_index_.bucket_count() * sizeof(void*);
  for (const auto& [id, l] : leases_) n += kHashNode + sizeof(id) + sizeof(l) + str(l.worker);
  n += leases_.bucket_count() * sizeof(void*);
  for (const auto& [r, v] : by_run_) n += kHashNode + sizeof(r) + sizeof(v) + v.capacity() * sizeof(uint64_t);
  n += by_run_.bucket_count() * sizeof(void*);
  return n;
}

}  // namespace btrl::scheduler
