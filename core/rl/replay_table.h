// ReplayTable: a run's replay buffer behind a rate limiter, with keyed inserts so a transition
// delivered twice (a retried message, a re-run episode) is detected and stored once. Reverb's
// Table is the model: no transport here; the learner service and the in-process trainer both
// call it.
//
// Keys are (episode, index within the episode) and must increase: a key at or below the last one
// inserted is a duplicate (AlreadyExists) and changes nothing.
//
// Thread safety: none; the owner serialises access.
#pragma once

#include <cstdint>
#include <span>

#include "core/common/random.h"
#include "core/common/status.h"
#include "core/rl/rate_limiter.h"
#include "core/rl/replay_buffer.h"

namespace btrl::rl {

struct TransitionKey {
  int64_t episode = -1;
  int32_t index = -1;
  auto operator<=>(const TransitionKey&) const = default;
};

class ReplayTable {
 public:
  ReplayTable(int obs_dim, int action_dim, int64_t capacity, const RateLimiterOptions& limiter);

  // Stores one transition. Errors, each leaving the table unchanged: AlreadyExists for a duplicate
  // key, FailedPrecondition when the rate limiter wants samples first, InvalidArgument for wrong
  // sizes or non-finite values (the message names which).
  Status Insert(TransitionKey key, std::span<const float> obs, std::span<const float> action,
                float reward, std::span<const float> next_obs, bool terminal);

  bool CanSample() const { return limiter_.CanSample(); }
  // One minibatch of `batch` uniform draws with replacement; requires CanSample().
  void Sample(int64_t batch, Rng& rng, SacBatch* out);

  const RateLimiter& limiter() const { return limiter_; }
  RateLimiter& limiter() { return limiter_; }
  ReplayBuffer& buffer() { return buffer_; }
  const ReplayBuffer& buffer() const { return buffer_; }
  TransitionKey last_key() const { return last_key_; }
  void set_last_key(TransitionKey k) { last_key_ = k; }
  int64_t duplicates() const { return duplicates_; }

 private:
  ReplayBuffer buffer_;
  RateLimiter limiter_;
  TransitionKey last_key_;
  int64_t duplicates_ = 0;
};

}  // namespace btrl::rl
