#include "services/common/stale_link.h"

#include <algorithm>
#include <chrono>
#include <thread>

#include "core/common/logging.h"

namespace btrl::service {

void StaleLinkWatch::Heard(double now, bool heard_here) {
  std::lock_guard<std::mutex> lock(mu_);
  last_status_ = now;
  silent_wait_ = kDeafS;
  if (heard_here) {
    unheard_since_ = 0;
  } else if (unheard_since_ == 0) {
    unheard_since_ = now;
  }
}

std::optional<std::string> StaleLinkWatch::Check(double now) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!suspect_.empty()) {
    std::string why = std::move(suspect_);
    suspect_.clear();
    return why;
  }
  if (unheard_since_ != 0 && now - unheard_since_ >= kUnheardS) {
    return "the scheduler has not heard this process for " + std::to_string(now - unheard_since_) +
           " s while it published its status";
  }
  if (last_status_ != 0) {
    if (now - last_status_ < kDeafS) return std::nullopt;
    return "no sweep status from the scheduler for " + std::to_string(now - last_status_) + " s";
  }
  if (created_ == 0 || now - created_ < silent_wait_) return std::nullopt;
  const double waited = now - created_;
  silent_wait_ = std::min(2 * silent_wait_, kSilentMaxS);
  return "no sweep status from any scheduler in the " + std::to_string(waited) +
         " s since the DDS participant was made (next try after " + std::to_string(silent_wait_) + " s)";
}

void StaleLinkWatch::Suspect(std::string why) {
  std::lock_guard<std::mutex> lock(mu_);
  suspect_ = std::move(why);
}

void StaleLinkWatch::Relinked(double now) {
  std::lock_guard<std::mutex> lock(mu_);
  unheard_since_ = 0;
  last_status_ = 0;
  created_ = now;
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
