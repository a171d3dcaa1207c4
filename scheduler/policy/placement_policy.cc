#include "scheduler/policy/placement_policy.h"

#include "core/common/logging.h"

namespace btrl::scheduler {

Status PlacementPolicy::AddRun(int64_t run, const RunShape& shape, int64_t committed, std::vector<CurveResult> curve,
                              const std::string& pool) {
  const std::string what = "run " + std::to_string(run);
  if (runs_.contains(run) || finished_ids_.contains(run)) return AlreadyExistsError(what + " is already in the sweep");
  if (shape.episodes < 1) return InvalidArgumentError(what + ": episodes is " + std::to_string(shape.episodes) + "; expected >= 1");
  if (shape.eval_every < 0) return InvalidArgumentError(what + ": eval_every is negative");
  if (shape.num_training < 1) return InvalidArgumentError(what + ": num_training is " + std::to_string(shape.num_training) + "; expected >= 1");
  if (shape.num_validation < 0) return InvalidArgumentError(what + ": num_validation is negative");
  if (committed < 0 || committed > shape.episodes) {
    return InvalidArgumentError(what + ": committed " + std::to_string(committed) + " is outside [0, " +
                                std::to_string(shape.episodes) + "]");
  }
  auto [it, inserted] = runs_.emplace(run, Run{RunProgress(shape, committed, std::move(curve))});
  it->second.pool = leases_.PoolId(pool);
  if (ready_.size() <= it->second.pool) ready_.resize(it->second.pool + 1);
  it->second.was_placed = committed > 0;  // resuming from the database counts as placed before
  Enqueue(run, it->second);
  return Status::Ok();
}

void PlacementPolicy::Enqueue(int64_t id, Run& r) {
  r.pending_key = {r.was_placed ? 0 : 1, next_arrival_++, id};
  pending_.insert(r.pending_key);
}

Status PlacementPolicy::AddLearner(const std::string& id, const std::string& host, int slots) {
  return slots_.AddLearner(id, host, slots);
}

Status PlacementPolicy::AddWorker(const std::string& id, const std::string& host, const std::vector<std::string>& pools) {
  return leases_.AddWorker(id, host, pools);
}

void PlacementPolicy::Unplace(int64_t id, Run& r, Displaced* out) {
  for (Lease& l : leases_.EndRun(id)) out->leases.push_back(std::move(l));
  r.progress.RewindToCommitted();
  r.phase = Phase::kPending;
  r.loaded = false;
  ReadyOf(r).Remove(id);
  Enqueue(id, r);
  out->runs.push_back(id);
  ++counters_.displaced_runs;
}

Displaced PlacementPolicy::LoseLearner(const std::string& id) {
  Displaced d;
  for (int64_t run : slots_.RemoveLearner(id)) Unplace(run, runs_.at(run), &d);
  counters_.lost_leases += d.leases.size();
  return d;
}

Displaced PlacementPolicy::LoseWorker(const std::string& id) {
  Displaced d;
  d.leases = leases_.RemoveWorker(id);
  std::vector<Lease> ahead;
  for (const Lease& l : d.leases) {
    auto it = runs_.find(l.run);
    if (it == runs_.end() || it->second.phase != Phase::kPlaced || it->second.epoch != l.run_epoch) continue;
    LoseItem(l, it->second, &ahead);
  }
  d.leases.insert(d.leases.end(), ahead.begin(), ahead.end());
  counters_.lost_leases += d.leases.size();
  return d;
}

Displaced PlacementPolicy::LoseHost(const std::string& host) {
  // Learners first: a run displaced with its learner needs none of its items handed out again.
  Displaced d;
  for (int64_t run : slots_.RemoveHost(host)) Unplace(run, runs_.at(run), &d);
  std::vector<Lease> ahead;
  for (Lease& l : leases_.RemoveHost(host)) {
    auto it = runs_.find(l.run);
    if (it != runs_.end() && it->second.phase == Phase::kPlaced && it->second.epoch == l.run_epoch) {
      LoseItem(l, it->second, &ahead);
    }
    d.leases.push_back(std::move(l));
  }
  d.leases.insert(d.leases.end(), ahead.begin(), ahead.end());
  counters_.lost_leases += d.leases.size();
  return d;
}

bool PlacementPolicy::RunLoaded(int64_t run, uint64_t epoch) {
  auto it = runs_.find(run);
  if (it == runs_.end() || it->second.phase != Phase::kPlaced || it->second.epoch != epoch) return false;
  if (!it->second.loaded) {
    it->second.loaded = true;
    Refresh(run, it->second);
  }
  return true;
}

void PlacementPolicy::Refresh(int64_t id, Run& r) {
  if (r.phase != Phase::kPlaced || !r.loaded) {
    ReadyOf(r).Remove(id);
    return;
  }
  const std::vector<WorkItem> next = r.progress.Ready(1);
  Readiness ready = Readiness::kNone;
  if (!next.empty()) {
    ready = next[0].kind != WorkKind::kTrain                   ? Readiness::kEval
            : next[0].episode == r.progress.train_done() ? Readiness::kTrain
                                                         : Readiness::kTrainAhead;
  }
  ReadyOf(r).Set(id, ready);
}

void PlacementPolicy::LoseItem(const Lease& lost, Run& r, std::vector<Lease>* ended) {
  r.progress.Lost(lost.item);
  const std::optional<WorkItem> next = r.progress.NextTrain();
  if (lost.item.kind == WorkKind::kTrain && next.has_value() && next->episode == r.progress.train_done()) {
    for (uint64_t id : leases_.LeaseIdsOf(lost.run)) {
      const Lease* l = leases_.Find(id);
      if (l == nullptr || l->item.kind != WorkKind::kTrain || l->item.episode <= r.progress.train_done()) continue;
      std::optional<Lease> e = leases_.End(id);
      r.progress.Lost(e->item);
      ended->push_back(std::move(*e));
      ++counters_.lost_leases;
    }
  }
  Refresh(lost.run, r);
}

PlacementPolicy::Run* PlacementPolicy::Current(uint64_t lease_id, Lease* lease) {
  std::optional<Lease> l = leases_.End(lease_id);
  if (!l.has_value()) return nullptr;
  *lease = std::move(*l);
  auto it = runs_.find(lease->run);
  // Leases end with their placement, so this holds; checked so a broken caller cannot corrupt a run.
  if (it == runs_.end() || it->second.phase != Phase::kPlaced || it->second.epoch != lease->run_epoch) return nullptr;
  return &it->second;
}

Settlement PlacementPolicy::CompleteTrain(uint64_t lease_id, const TrainResult& result) {
  Lease lease;
  Run* r = Current(lease_id, &lease);
  if (r == nullptr) {
    ++counters_.rejected;
    return {};
  }
  if (lease.item.kind != WorkKind::kTrain || result.episode != lease.item.episode || !r->progress.CompleteTrain(result)) {
    Settlement refused;
    LoseItem(lease, *r, &refused.ended);  // the item goes out again
    ++counters_.rejected;
    return refused;
  }
  return Settle(lease.run, *r);
}

Settlement PlacementPolicy::CompleteEval(uint64_t lease_id, const EvalResult& result) {
  Lease lease;
  Run* r = Current(lease_id, &lease);
  if (r == nullptr) {
    ++counters_.rejected;
    return {};
  }
  if (lease.item.kind == WorkKind::kTrain || result.context_index != lease.item.context_index ||
      !r->progress.CompleteEval(lease.item, result)) {
    Settlement refused;
    LoseItem(lease, *r, &refused.ended);
    ++counters_.rejected;
    return refused;
  }
  return Settle(lease.run, *r);
}

Displaced PlacementPolicy::FailLease(uint64_t lease_id) {
  Displaced d;
  Lease lease;
  Run* r = Current(lease_id, &lease);
  if (lease.id == 0) return d;  // not out
  d.leases.push_back(lease);
  if (r != nullptr) LoseItem(lease, *r, &d.leases);
  return d;
}

Settlement PlacementPolicy::OfferCheckpoint(int64_t run, uint64_t epoch, PendingCheckpoint c) {
  auto it = runs_.find(run);
  if (it == runs_.end() || it->second.phase != Phase::kPlaced || it->second.epoch != epoch ||
      !it->second.progress.OfferCheckpoint(std::move(c))) {
    ++counters_.rejected;
    return {};
  }
  return Settle(run, it->second);
}

Settlement PlacementPolicy::Settle(int64_t id, Run& r) {
  Settlement s;
  s.accepted = true;
  while (std::optional<Commit> c = r.progress.TakeCommit()) {
    s.commits.push_back(std::move(*c));
    ++counters_.commits;
  }
  if (!r.progress.Finished()) {
    if (r.progress.train_done() >= r.progress.shape().episodes) slots_.Relieve(id);  // evaluations only
    Refresh(id, r);
    return s;
  }
  s.finished = r.progress.Validation();
  if (const std::string* l = slots_.LearnerOf(id)) s.learner = *l;
  leases_.EndRun(id);  // none should be out; a finished run holds nothing
  slots_.Release(id);
  ReadyOf(r).Remove(id);
  runs_.erase(id);  // r is gone from here on
  finished_ids_.insert(id);
  ++counters_.finished;
  return s;
}

std::vector<Lease> PlacementPolicy::RemoveRun(int64_t run) {
  auto it = runs_.find(run);
  if (it == runs_.end()) return {};
  std::vector<Lease> ended = leases_.EndRun(run);
  if (it->second.phase == Phase::kPending) pending_.erase(it->second.pending_key);
  slots_.Release(run);
  ReadyOf(it->second).Remove(run);
  runs_.erase(it);
  return ended;
}

Decisions PlacementPolicy::Decide(double now) {
  Decisions d;
  while (!pending_.empty() && slots_.free_slots() > 0) {
    const int64_t id = std::get<2>(*pending_.begin());
    pending_.erase(pending_.begin());
    Run& r = runs_.at(id);
    std::optional<std::string> learner = slots_.Acquire(id);
    BTRL_CHECK(learner.has_value()) << "a free slot disappeared";
    r.phase = Phase::kPlaced;
    r.epoch = next_epoch_++;
    r.loaded = false;
    r.was_placed = true;
    // A run back for its evaluations only (training was over when its learner went) needs no slot.
    if (r.progress.train_done() >= r.progress.shape().episodes) slots_.Relieve(id);
    d.placements.push_back({id, std::move(*learner), r.epoch, r.progress.committed()});
    ++counters_.placements;
  }
  // Pools in turn, starting one further each call, so no pool's runs always come first for the
  // workers that serve several.
  const uint32_t pools = static_cast<uint32_t>(ready_.size());
  for (uint32_t k = 0; k < pools && leases_.HasIdle(); ++k) {
    const uint32_t pool = (next_pool_ + k) % pools;
    while (leases_.HasIdle(pool)) {
      std::optional<int64_t> id = ready_[pool].Pop();
      if (!id.has_value()) break;
      Run& r = runs_.at(*id);
      const std::vector<WorkItem> next = r.progress.Ready(1);
      if (next.empty()) continue;  // defensive: Refresh keeps the queue current
      const Lease& lease = leases_.Grant(pool, *id, r.epoch, next[0], now);
      r.progress.Leased(next[0]);
      d.assignments.push_back(lease);
      ++counters_.assignments;
      Refresh(*id, r);
    }
  }
  if (pools > 0) next_pool_ = (next_pool_ + 1) % pools;
  return d;
}

const RunProgress* PlacementPolicy::Progress(int64_t run) const {
  auto it = runs_.find(run);
  return it == runs_.end() ? nullptr : &it->second.progress;
}

bool PlacementPolicy::IsPlaced(int64_t run) const {
  auto it = runs_.find(run);
  return it != runs_.end() && it->second.phase == Phase::kPlaced;
}

uint64_t PlacementPolicy::EpochOf(int64_t run) const {
  auto it = runs_.find(run);
  return it != runs_.end() && it->second.phase == Phase::kPlaced ? it->second.epoch : 0;
}

bool PlacementPolicy::IsLoaded(int64_t run) const {
  auto it = runs_.find(run);
  return it != runs_.end() && it->second.phase == Phase::kPlaced && it->second.loaded;
}

size_t PlacementPolicy::ApproxBytes() const {
  constexpr size_t kNode = 48, kHashNode = 32;
  size_t n = sizeof(*this) + slots_.ApproxBytes() + leases_.ApproxBytes();
  for (const ReadyQueue& q : ready_) n += q.ApproxBytes();
  for (const auto& [id, r] : runs_) n += kHashNode + sizeof(id) + sizeof(Run) - sizeof(RunProgress) + r.progress.ApproxBytes();
  n += runs_.bucket_count() * sizeof(void*);
  n += pending_.size() * (kNode + sizeof(std::tuple<int, uint64_t, int64_t>));
  n += finished_ids_.size() * (kHashNode + sizeof(int64_t)) + finished_ids_.bucket_count() * sizeof(void*);
  return n;
}

}  // namespace btrl::scheduler
