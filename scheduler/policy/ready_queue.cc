#include "scheduler/policy/ready_queue.h"

namespace btrl::scheduler {

void ReadyQueue::Set(int64_t run, Readiness r) {
  auto it = runs_.find(run);
  const Readiness now = it == runs_.end() ? Readiness::kNone : it->second.r;
  if (now == r) return;  // keeps its place in line
  // With no live entry left, every entry in that line is stale: dropping them bounds the lines by
  // the runs queued (plus what went stale since the line was last empty).
  if (now != Readiness::kNone) {
    Line& old = lines_[LineOf(now)];
    if (--old.count == 0) old.q.clear();
  }
  if (r == Readiness::kNone) {
    runs_.erase(it);  // its line entry goes stale
    return;
  }
  Entry& e = runs_[run];
  e.r = r;
  e.mark = next_mark_++;
  Line& line = lines_[LineOf(r)];
  line.q.push_back({run, e.mark});
  ++line.count;
}

std::optional<int64_t> ReadyQueue::Pop() {
  for (Line& line : lines_) {
    while (line.count > 0 && !line.q.empty()) {
      auto [run, mark] = line.q.front();
      line.q.pop_front();
      auto it = runs_.find(run);
      if (it == runs_.end() || it->second.mark != mark) continue;
      if (--line.count == 0) line.q.clear();
      runs_.erase(it);
      return run;
    }
  }
  return std::nullopt;
}

Readiness ReadyQueue::Of(int64_t run) const {
  auto it = runs_.find(run);
  return it == runs_.end() ? Readiness::kNone : it->second.r;
}

size_t ReadyQueue::ApproxBytes() const {
  constexpr size_t kHashNode = 32;
  size_t n = sizeof(*this) + runs_.size() * (kHashNode + sizeof(int64_t) + sizeof(Entry)) +
             runs_.bucket_count() * sizeof(void*);
  for (const Line& line : lines_) n += line.q.size() * sizeof(std::pair<int64_t, uint64_t>);
  return n;
}

}  // namespace btrl::scheduler
