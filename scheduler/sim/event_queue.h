// EventQueue: a discrete-event simulation's pending events in time order. Events at the same time
// come out in the order they were pushed, so a simulation driven by a seeded random stream is
// reproducible event for event. O(log n) push and pop.
//
// Thread safety: none.
#pragma once

#include <cstdint>
#include <queue>
#include <utility>
#include <vector>

namespace btrl::scheduler::sim {

template <typename Event>
class EventQueue {
 public:
  // Schedules `e` at simulated time `t` (seconds).
  void Push(double t, Event e) { heap_.push(Entry{t, next_++, std::move(e)}); }
  bool empty() const { return heap_.empty(); }
  size_t size() const { return heap_.size(); }
  double next_time() const { return heap_.top().t; }
  // The earliest event and its time. Calling it on an empty queue is a bug.
  std::pair<double, Event> Pop() {
    Entry top = heap_.top();
    heap_.pop();
    return {top.t, std::move(top.e)};
  }

 private:
  struct Entry {
    double t;
    uint64_t seq;
    Event e;
    bool operator>(const Entry& o) const { return t != o.t ? t > o.t : seq > o.seq; }
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap_;
  uint64_t next_ = 0;
};

}  // namespace btrl::scheduler::sim
