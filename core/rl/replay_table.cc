#include "core/rl/replay_table.h"

#include <string>

#include "core/common/logging.h"

namespace btrl::rl {

ReplayTable::ReplayTable(int obs_dim, int action_dim, int64_t capacity,
                         const RateLimiterOptions& limiter)
    : buffer_(obs_dim, action_dim, capacity), limiter_(limiter) {}

Status ReplayTable::Insert(TransitionKey key, std::span<const float> obs,
                           std::span<const float> action, float reward,
                           std::span<const float> next_obs, bool terminal) {
  if (key <= last_key_) {
    ++duplicates_;
    return AlreadyExistsError("transition (episode " + std::to_string(key.episode) + ", index " +
                              std::to_string(key.index) + ") is already in the table (last: episode " +
                              std::to_string(last_key_.episode) + ", index " +
                              std::to_string(last_key_.index) + ")");
  }
  if (!limiter_.CanInsert()) {
    return FailedPreconditionError("the rate limiter needs " +
                                  std::to_string(limiter_.options().samples_per_insert) +
                                  " samples per insert before the next transition");
  }
  BTRL_RETURN_IF_ERROR(buffer_.Add(obs, action, reward, next_obs, terminal));
  limiter_.Inserted();
  last_key_ = key;
  return Status::Ok();
}

void ReplayTable::Sample(int64_t batch, Rng& rng, SacBatch* out) {
  BTRL_CHECK(limiter_.CanSample()) << "ReplayTable::Sample while the rate limiter forbids it";
  buffer_.Sample(batch, rng, out);
  limiter_.Sampled();
}

}  // namespace btrl::rl
