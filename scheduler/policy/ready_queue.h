// ReadyQueue: the runs that have work to hand out, in the order idle workers get it. Runs with
// evaluation work come first (it runs in parallel and gates commits), then runs whose next training
// episode waits, then runs whose only ready work is a training episode ahead of one still out (with a
// training window of 2 its worker waits at the learner until the one before has ended); within each,
// first come first served, and a run that just got an item joins the back again (round robin), so no
// run starves.
//
// The owner calls Set(run, readiness) whenever what a run has ready may have changed (a lease
// granted, a result, a lost lease, a placement); Pop returns the next run and forgets it until the
// next Set. A Set that does not change a run's readiness keeps its place. Entries that went stale
// are skipped when popped, so every operation is O(1) amortised: a decision never scans the runs.
//
// Thread safety: none; the scheduler's loop owns it.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <unordered_map>
#include <utility>

namespace btrl::scheduler {

enum class Readiness { kNone, kEval, kTrain, kTrainAhead };

class ReadyQueue {
 public:
  void Set(int64_t run, Readiness r);
  void Remove(int64_t run) { Set(run, Readiness::kNone); }
  // The next run to serve (evaluation work first, training ahead last), removed from the queue;
  // nullopt when empty.
  std::optional<int64_t> Pop();
  Readiness Of(int64_t run) const;
  // Runs queued now (with eval or train work).
  size_t size() const { return runs_.size(); }
  size_t ApproxBytes() const;

 private:
  struct Entry {
    Readiness r = Readiness::kNone;
    uint64_t mark = 0;
  };
  struct Line {
    std::deque<std::pair<int64_t, uint64_t>> q;  // (run, mark); stale entries skipped
    size_t count = 0;                            // live entries
  };
  static constexpr int kLines = 3;  // kEval, kTrain, kTrainAhead
  static int LineOf(Readiness r) { return static_cast<int>(r) - 1; }

  std::unordered_map<int64_t, Entry> runs_;  // queued runs only
  Line lines_[kLines];
  uint64_t next_mark_ = 1;
};

}  // namespace btrl::scheduler
