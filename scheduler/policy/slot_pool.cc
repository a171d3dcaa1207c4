#include "scheduler/policy/slot_pool.h"

#include <algorithm>

#include "core/common/logging.h"

namespace btrl::scheduler {

Status SlotPool::AddLearner(const std::string& id, const std::string& host, int slots) {
  if (id.empty()) return InvalidArgumentError("a learner needs an id");
  if (host.empty()) return InvalidArgumentError("learner '" + id + "' has no host");
  if (slots < 1) return InvalidArgumentError("learner '" + id + "' offers " + std::to_string(slots) + " slots; expected >= 1");
  if (learners_.contains(id)) return AlreadyExistsError("learner '" + id + "' is already present");
  learners_[id] = Learner{host, slots, {}};
  by_host_[host].insert(id);
  free_.insert({-slots, id});
  total_slots_ += slots;
  return Status::Ok();
}

std::vector<int64_t> SlotPool::RemoveLearner(const std::string& id) {
  auto it = learners_.find(id);
  if (it == learners_.end()) return {};
  Learner& l = it->second;
  std::vector<int64_t> runs(l.runs.begin(), l.runs.end());
  runs.insert(runs.end(), l.relieved.begin(), l.relieved.end());
  std::sort(runs.begin(), runs.end());
  for (int64_t r : runs) run_learner_.erase(r);
  holding_ -= static_cast<int>(l.runs.size());
  if (FreeOf(l) > 0) free_.erase({-FreeOf(l), id});
  total_slots_ -= l.slots;
  auto h = by_host_.find(l.host);
  h->second.erase(id);
  if (h->second.empty()) by_host_.erase(h);
  learners_.erase(it);
  return runs;
}

std::vector<int64_t> SlotPool::RemoveHost(const std::string& host) {
  auto h = by_host_.find(host);
  if (h == by_host_.end()) return {};
  const std::vector<std::string> ids(h->second.begin(), h->second.end());
  std::vector<int64_t> runs;
  for (const std::string& id : ids) {
    std::vector<int64_t> r = RemoveLearner(id);
    runs.insert(runs.end(), r.begin(), r.end());
  }
  std::sort(runs.begin(), runs.end());
  return runs;
}

std::optional<std::string> SlotPool::Acquire(int64_t run) {
  BTRL_CHECK(!run_learner_.contains(run)) << "run " << run << " already holds a slot";
  if (free_.empty()) return std::nullopt;
  auto top = free_.begin();
  const std::string id = top->second;
  free_.erase(top);
  Learner& l = learners_.at(id);
  l.runs.insert(run);
  if (FreeOf(l) > 0) free_.insert({-FreeOf(l), id});
  run_learner_[run] = id;
  ++holding_;
  return id;
}

bool SlotPool::Relieve(int64_t run) {
  auto it = run_learner_.find(run);
  if (it == run_learner_.end()) return false;
  Learner& l = learners_.at(it->second);
  if (!l.runs.contains(run)) return false;
  if (FreeOf(l) > 0) free_.erase({-FreeOf(l), it->second});
  l.runs.erase(run);
  l.relieved.insert(run);
  free_.insert({-FreeOf(l), it->second});
  --holding_;
  return true;
}

bool SlotPool::Release(int64_t run) {
  auto it = run_learner_.find(run);
  if (it == run_learner_.end()) return false;
  Learner& l = learners_.at(it->second);
  if (l.relieved.erase(run) == 0) {
    if (FreeOf(l) > 0) free_.erase({-FreeOf(l), it->second});
    l.runs.erase(run);
    free_.insert({-FreeOf(l), it->second});
    --holding_;
  }
  run_learner_.erase(it);
  return true;
}

const std::string* SlotPool::LearnerOf(int64_t run) const {
  auto it = run_learner_.find(run);
  return it == run_learner_.end() ? nullptr : &it->second;
}

const std::string* SlotPool::HostOf(const std::string& id) const {
  auto it = learners_.find(id);
  return it == learners_.end() ? nullptr : &it->second.host;
}

size_t SlotPool::ApproxBytes() const {
  constexpr size_t kNode = 48;     // red-black tree node header + allocator header
  constexpr size_t kHashNode = 32; // hash node: next pointer, cached hash, allocator header
  size_t n = sizeof(*this);
  for (const auto& [id, l] : learners_) {
    n += kNode + sizeof(id) + sizeof(l) + (l.runs.size() + l.relieved.size()) * (kNode + sizeof(int64_t));
  }
  for (const auto& [host, ids] : by_host_) n += kNode + sizeof(host) + sizeof(ids) + ids.size() * (kNode + sizeof(std::string));
  n += free_.size() * (kNode + sizeof(std::pair<int, std::string>));
  n += run_learner_.size() * (kHashNode + sizeof(int64_t) + sizeof(std::string)) + run_learner_.bucket_count() * sizeof(void*);
  return n;
}

}  // namespace btrl::scheduler
