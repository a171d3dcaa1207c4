// LearnerService (`btrl learner`): hosts runs placed by the scheduler, one per slot (a thread; one
// slot per core by default), each a RunServer answering the central-inference stream of its
// workers over DDS. It restores a run from the checkpoint the scheduler sends, publishes a
// checkpoint (learner state + replay rows, in chunks) at every checkpoint boundary, the policy
// weights at every evaluation point, and its status (hosted runs, rates, rejected input) every
// 250 ms.
//
// Bad input never reaches a RunServer unchecked: requests for unknown runs or stale placements,
// other protocol versions, oversized or non-finite payloads are answered REPLY_REJECTED, counted in
// LearnerStatus and logged (rate-limited).
//
// Thread safety: Run() blocks on the calling thread until Stop(); Stop() only sets a flag and may be
// called from a signal handler (through the flag it is given).
#pragma once

#include <atomic>
#include <memory>
#include <string>

#include "core/common/status.h"
#include "services/common/dds.h"

namespace btrl::learner {

struct LearnerOptions {
  std::string learner_id;  // empty: "<host>/learner-<pid>"
  int slots = 0;           // 0: one per core
  dds::DdsOptions dds;
  // Serve workers on this host over the same-host action channel too (services/common/local_channel.h;
  // only with the btrl_local profile and DDS-Security off).
  bool local_channel = true;
};

class LearnerService {
 public:
  static StatusOr<std::unique_ptr<LearnerService>> Create(const LearnerOptions& options);
  ~LearnerService();
  // Serves until *stop becomes true (or Stop()).
  Status Run(const std::atomic<bool>* stop);
  void Stop();

 private:
  class Impl;
  explicit LearnerService(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace btrl::learner
