#include "core/rl/rate_limiter.h"

#include <cmath>

#include "core/common/logging.h"

namespace btrl::rl {

Status RateLimiterOptions::Validate() const {
  if (!(samples_per_insert >= 0) || !std::isfinite(samples_per_insert)) {
    return InvalidArgumentError("rate limiter samples_per_insert must be a finite number >= 0");
  }
  if (min_size_to_sample < 1) return InvalidArgumentError("rate limiter min_size_to_sample must be >= 1");
  if (!(min_diff <= max_diff)) return InvalidArgumentError("rate limiter min_diff must be <= max_diff");
  return Status::Ok();
}

RateLimiter::RateLimiter(const RateLimiterOptions& options) : options_(options) {
  BTRL_CHECK(options_.Validate().ok()) << options_.Validate();
}

RateLimiterOptions RateLimiter::Sb3(int64_t learning_starts, int gradient_steps, int max_lag) {
  BTRL_CHECK(max_lag >= 0) << "RateLimiter::Sb3: max_lag " << max_lag << " < 0";
  RateLimiterOptions o;
  o.samples_per_insert = gradient_steps;
  o.min_size_to_sample = learning_starts + 1;
  o.min_diff = static_cast<double>(learning_starts) * gradient_steps;
  o.max_diff = o.min_diff + static_cast<double>(gradient_steps) * (max_lag + 1);
  return o;
}

bool RateLimiter::CanInsert() const {
  if (inserts_ < options_.min_size_to_sample) return true;
  return Diff() + options_.samples_per_insert <= options_.max_diff;
}

bool RateLimiter::CanSample() const {
  if (inserts_ < options_.min_size_to_sample) return false;
  return Diff() - 1.0 >= options_.min_diff;
}

int64_t RateLimiter::SamplesAllowed() const {
  if (inserts_ < options_.min_size_to_sample) return 0;
  const double owed = std::floor(Diff() - options_.min_diff);
  return owed > 0 ? static_cast<int64_t>(owed) : 0;
}

}  // namespace btrl::rl
