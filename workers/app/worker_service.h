// WorkerService (`btrl worker`): runs whatever episodes the scheduler assigns it — training and
// deterministic evaluation, any task it has — in its own Bullet worlds, asking the run's learner for
// each action over DDS (central inference: the observation goes out with the transition completed
// before it; the action comes back) and publishing one EpisodeSummary per finished assignment. It
// announces itself (WorkerStatus) every 200 ms; the scheduler treats silence as death.
//
// An episode whose lease is cancelled, whose learner rejects it or stays silent past the action
// timeout is halted (the tree's running motion stops) and reported failed with the reason; the
// scheduler assigns it again, and the learner's per-episode cache makes the repeat exact.
//
// With `hardware` set it is a hardware worker (workers/app/hardware_session.h): it announces
// only the hardware tasks (pivoting-hw) with `hardware` true, runs their episodes on the robot
// behind the robot bridge with the operator in the loop, and reports an aborted episode (operator
// abort, silent bridge) as failed with `aborted` set, which the scheduler hands out again without
// counting it against the run. A simulation worker never announces a hardware task.
//
// Thread safety: Run() blocks until the stop flag; DDS callbacks only queue work.
#pragma once

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "services/common/dds.h"
#include "workers/app/hardware_session.h"

namespace btrl::worker {

struct WorkerOptions {
  std::string worker_id;        // empty: "<host>/worker-<pid>"
  dds::DdsOptions dds;
  double action_timeout_s = 30; // no reply for this long: the learner is gone, the episode fails
  std::optional<HardwareOptions> hardware;  // set: a hardware worker on this robot
  // Ask a learner on this host over the same-host action channel (services/common/local_channel.h;
  // only with the btrl_local profile and DDS-Security off); DDS when it has none.
  bool local_channel = true;
};

class WorkerService {
 public:
  static StatusOr<std::unique_ptr<WorkerService>> Create(const WorkerOptions& options);
  ~WorkerService();
  Status Run(const std::atomic<bool>* stop);

 private:
  class Impl;
  explicit WorkerService(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace btrl::worker
