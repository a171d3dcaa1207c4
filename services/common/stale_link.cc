#include "services/common/stale_link.h"

namespace btrl::service {

void StaleLinkWatch::Heard(double now, bool heard_here) {
  std::lock_guard<std::mutex> lock(mu_);
  last_status_ = now;
  if (heard_here) {
    unheard_since_ = 0;
  } else if (unheard_since_ == 0) {
    unheard_since_ = now;
  }
}

std::optional<std::string> StaleLinkWatch::Check(double now) {
  std::lock_guard<std::mutex> lock(mu_);
  if (last_status_ != 0) retry_at_ = 0;  // heard again
  const bool unheard = unheard_since_ != 0 && now - unheard_since_ >= kUnheardS;
  const bool deaf = last_status_ != 0 && now - last_status_ >= kDeafS;
  const bool retry = retry_at_ != 0 && now >= retry_at_;
  if (!suspect_.empty()) {
    std::string why = std::move(suspect_);
    suspect_.clear();
    return why;
  }
  if (!unheard && !deaf && !retry) return std::nullopt;
  if (retry) {
    backoff_ *= 2;
    retry_at_ = backoff_ > 64 ? 0 : now + backoff_;
  } else {
    backoff_ = 8;
    retry_at_ = now + backoff_;
  }
  if (unheard) {
    return "the scheduler has not heard this process for " + std::to_string(now - unheard_since_) +
           " s while it published its status";
  }
  if (deaf) return "no sweep status from the scheduler for " + std::to_string(now - last_status_) + " s";
  return "still no sweep status since the DDS participant was re-created";
}

void StaleLinkWatch::Suspect(std::string why) {
  std::lock_guard<std::mutex> lock(mu_);
  suspect_ = std::move(why);
}

void StaleLinkWatch::Relinked() {
  std::lock_guard<std::mutex> lock(mu_);
  unheard_since_ = 0;
  last_status_ = 0;
}

}  // namespace btrl::service
