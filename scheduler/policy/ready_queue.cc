#include "scheduler/policy/ready_queue.h"

namespace btrl::scheduler {

void ReadyQueue::Set(int64_t run, Readiness r) {
  auto it = runs_.find(run);
  const Readiness now = it == runs_.end() ? Readiness::kNone : it->second.r;
  if (now == r) return;  // keeps its place in line
  // With no live entry left, every entry in that queue is stale: dropping them bounds the queues
  // by the runs queued (plus what went stale since the queue was last empty).
  if (now == Readiness::kEval && --eval_count_ == 0) eval_.clear();
  if (now == Readiness::kTrain && --train_count_ == 0) train_.clear();
  if (r == Readiness::kNone) {
    runs_.erase(it);  // its queue entry goes stale
    return;
  }
  Entry& e = runs_[run];
  e.r = r;
  e.mark = next_mark_++;
  if (r == Readiness::kEval) {
    eval_.push_back({run, e.mark});
    ++eval_count_;
  } else {
    train_.push_back({run, e.mark});
    ++train_count_;
  }
}

std::optional<int64_t> ReadyQueue::PopFrom(std::deque<std::pair<int64_t, uint64_t>>& q, size_t& count) {
  while (count > 0 && !q.empty()) {
    auto [run, mark] = q.front();
    q.pop_front();
    auto it = runs_.find(run);
    if (it == runs_.end() || it->second.mark != mark) continue;
    if (--count == 0) q.clear();
    runs_.erase(it);
    return run;
  }
  return std::nullopt;
}

std::optional<int64_t> ReadyQueue::Pop() {
  if (auto r = PopFrom(eval_, eval_count_)) return r;
  return PopFrom(train_, train_count_);
}

Readiness ReadyQueue::Of(int64_t run) const {
  auto it = runs_.find(run);
  return it == runs_.end() ? Readiness::kNone : it->second.r;
}

size_t ReadyQueue::ApproxBytes() const {
  constexpr size_t kHashNode = 32;
  return sizeof(*this) + runs_.size() * (kHashNode + sizeof(int64_t) + sizeof(Entry)) +
         runs_.bucket_count() * sizeof(void*) + (eval_.size() + train_.size()) * sizeof(std::pair<int64_t, uint64_t>);
}

}  // namespace btrl::scheduler
