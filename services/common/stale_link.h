// StaleLinkWatch: when a process should re-create its DDS participant after a network outage.
//
// Fast DDS 2.9 with a discovery server: after an outage longer than the participant lease (5 s)
// the server and the scheduler drop this process, but this process need not drop them (the
// server's lease is longer), so it keeps its old matches, never announces its endpoints again,
// and stays unheard, and deaf to the scheduler, for good (tests/multihost/netns_sweep.sh saw this
// with 6-10 s outages; a fresh participant on the same host was discovered at once). On one host
// the same happened without any outage: after the scheduler was SIGKILLed and restarted, and once
// at a job's start, no status ever got through (the sweep waited for good; CI, service_e2e and
// slurm_sweep). The signs, seen from the process, come from the scheduler's sweep status (every
// 0.5 s, also while it has no sweep):
//   unheard  it arrives but says the scheduler does not hear this process (a worker not listed or
//            listed not alive, a learner's slots missing) for kUnheardS;
//   deaf     it stops arriving for kDeafS after it did;
//   silent   none has arrived since the participant was made, kDeafS after that, then after 16,
//            32 and 64 s, then every 64 s: a scheduler that is not there yet costs a re-creation
//            a minute; one that is there but unreachable is reached as soon as a fresh participant
//            can reach it.
// Then the owner builds a new participant, which is discovered afresh.
//
// Pure (times are passed in, seconds > 0 on a monotonic clock); thread-safe: Heard() comes from a
// DDS listener thread, Check() and Relinked() from the owner's loop.
#pragma once

#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <utility>

#include "core/common/status.h"

namespace btrl::service {

class StaleLinkWatch {
 public:
  static constexpr double kUnheardS = 3.0;
  // Longer than the participant lease (5 s): a shorter outage heals by itself, and re-creating the
  // participant then only slows the rejoin (a fresh discovery through the server).
  static constexpr double kDeafS = 8.0;
  static constexpr double kSilentMaxS = 64.0;

  // A sweep status arrived at `now`; `heard_here`: it shows the scheduler hears this process.
  void Heard(double now, bool heard_here);
  // Why the link looks stale at `now` (and the retry is armed), or nullopt: nothing to do.
  std::optional<std::string> Check(double now);
  // The owner saw a sign of its own (e.g. requests a peer never answers): the next Check() says so.
  void Suspect(std::string why);
  // A participant was made at `now` (the first one, or a re-creation): forget what an old one heard.
  void Relinked(double now);

 private:
  std::mutex mu_;
  double unheard_since_ = 0;  // when a status first said this process is not heard (0: it does not)
  double last_status_ = 0;    // when a status last arrived on the current participant (0: none yet)
  double created_ = 0;        // when the current participant was made (0: not said yet)
  double silent_wait_ = kDeafS;  // how long a participant that has heard nothing waits (doubling, up to 64 s)
  std::string suspect_;       // Suspect()'s reason, until Check() reports it
};

// Re-creates a participant after StaleLinkWatch said so: `connect` (with a short discovery wait:
// a client made while the network is down is not seen to connect once it returns, Fast DDS 2.9, so
// a fresh attempt every second rejoins sooner) until it succeeds or `stopping`; `who` names the
// process in the log. False: stopped before a participant was made.
bool Reconnect(const std::string& who, const std::function<Status()>& connect, const std::function<bool()>& stopping);

// Logs, once per process, that the sweep status cannot be read (`watch`: creating its reader), so
// a stale link will not be noticed: an identity issued before the role was granted the topic.
void WarnIfUnwatched(const std::string& who, const Status& watch, bool first);

}  // namespace btrl::service
