#include "services/common/stale_link.h"

#include <chrono>
#include <thread>

#include "core/common/logging.h"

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

bool Reconnect(const std::string& who, const std::function<Status()>& connect, const std::function<bool()>& stopping) {
  for (;;) {
    Status st = connect();
    if (st.ok()) return true;
    BTRL_LOG(WARNING) << who << ": re-creating the DDS participant failed: " << st.message() << "; retrying in 1 s";
    for (int i = 0; i < 10 && !stopping(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (stopping()) return false;
  }
}

void WarnIfUnwatched(const std::string& who, const Status& watch, bool first) {
  if (watch.ok() || !first) return;
  BTRL_LOG(WARNING) << who << ": cannot read the sweep status (" << watch.message()
                    << "); a stale DDS link after a network outage will not be noticed (re-issue the identity "
                       "with `btrl pki issue`)";
}

}  // namespace btrl::service
