// Clock: the time an episode runs on. Simulation advances a ManualClock by a fixed step per tick;
// a robot uses SteadyClock (wall time). BT Timeout/Delay nodes read it in milliseconds.
//
// Thread safety: ManualClock is not thread-safe (one episode, one thread); SteadyClock is.
#pragma once

#include <chrono>
#include <cstdint>

namespace btrl {

class Clock {
 public:
  virtual ~Clock() = default;
  // Monotonic time in microseconds since an arbitrary origin.
  virtual int64_t NowMicros() const = 0;
  int64_t NowMillis() const { return NowMicros() / 1000; }
};

class ManualClock final : public Clock {
 public:
  explicit ManualClock(int64_t start_micros = 0) : now_(start_micros) {}
  int64_t NowMicros() const override { return now_; }
  void AdvanceMicros(int64_t dt) { now_ += dt; }
  void SetMicros(int64_t t) { now_ = t; }

 private:
  int64_t now_;
};

class SteadyClock final : public Clock {
 public:
  int64_t NowMicros() const override {
    return std::chrono::duration_cast<std::chrono::microseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
};

}  // namespace btrl
