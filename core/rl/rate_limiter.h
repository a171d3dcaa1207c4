// RateLimiter: keeps the ratio of samples (here: gradient steps, one minibatch each) to inserted
// transitions within bounds, as Reverb's RateLimiter does for a replay table. It is pure
// bookkeeping: the caller asks CanInsert/CanSample and reports what it did; nothing blocks here,
// so the same object serves the single-process loop and the learner service (which waits on a
// condition variable around it).
//
// With diff = inserts * samples_per_insert - samples:
//   - sampling needs inserts >= min_size_to_sample and diff - 1 >= min_diff;
//   - inserting needs inserts < min_size_to_sample or diff + samples_per_insert <= max_diff.
// Stable-Baselines3's "after learning_starts, gradient_steps updates per environment step" is
// Sb3(learning_starts, gradient_steps): min_size = learning_starts + 1, min_diff =
// (min_size - 1) * spi and max_diff = min_diff + spi, so each insert past the warm-up allows exactly
// spi samples and the next insert waits until they are taken. Sb3(..., max_lag = k) lets up to
// k inserts' samples stay owed (max_diff = min_diff + spi * (k + 1)): a learner that acts before
// it trains (max_policy_lag k) can still insert.
//
// Thread safety: none; guard it with the table's lock.
#pragma once

#include <cstdint>

#include "core/common/status.h"

namespace btrl::rl {

struct RateLimiterOptions {
  double samples_per_insert = 1.0;  // gradient steps per inserted transition
  int64_t min_size_to_sample = 1;   // inserts before the first sample
  double min_diff = 0.0;            // see the header comment
  double max_diff = 1.0;

  Status Validate() const;
};

class RateLimiter {
 public:
  explicit RateLimiter(const RateLimiterOptions& options);

  // SB3's schedule (see the header comment); gradient_steps may be 0 (never sample). max_lag:
  // inserts whose samples may still be owed when the next one comes.
  static RateLimiterOptions Sb3(int64_t learning_starts, int gradient_steps, int max_lag = 0);

  const RateLimiterOptions& options() const { return options_; }
  bool CanInsert() const;
  bool CanSample() const;
  // How many samples may be taken now (CanSample() is SamplesAllowed() > 0).
  int64_t SamplesAllowed() const;
  void Inserted() { ++inserts_; }
  void Sampled() { ++samples_; }

  int64_t inserts() const { return inserts_; }
  int64_t samples() const { return samples_; }
  // For checkpoints: the counters only (options come from the run's configuration).
  void Restore(int64_t inserts, int64_t samples) { inserts_ = inserts; samples_ = samples; }

 private:
  double Diff() const { return static_cast<double>(inserts_) * options_.samples_per_insert - static_cast<double>(samples_); }

  RateLimiterOptions options_;
  int64_t inserts_ = 0;
  int64_t samples_ = 0;
};

}  // namespace btrl::rl
