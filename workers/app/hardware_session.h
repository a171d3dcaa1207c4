// HardwareSession: what turns `btrl worker` into a hardware worker (`--hardware --robot ID`) — the
// robot behind the robot bridge (workers/robot/dds_bridge.h, docs/robot-bridge.md), the tasks it
// serves (pivoting-hw), and the operator in the terminal:
//   - before each episode it waits for a live bridge, says which box to place and waits for the
//     operator's confirmation: a line on stdin (Enter), or `btrl hw ready --robot ID` from another
//     terminal (a file <signal_dir>/<ID>.ready, consumed);
//   - during an episode it prints the progress every second and aborts it when the operator asks
//     (`btrl hw abort --robot ID`: <signal_dir>/<ID>.abort, or the worker's SIGINT/SIGTERM) or the
//     bridge goes silent: the robot is told to stop, the episode's stop flag is raised (the tree
//     halts), and EndEpisode() returns the reason, so the worker reports the episode aborted and
//     records nothing of it;
//   - after a silent bridge the next episode waits for the bridge to come back;
//   - a robot that cannot see the box (its status says the tilt is unknown) leaves the box to the
//     operator: `btrl hw dropped --robot ID` during an episode fails it as a drop, and when the
//     tree ends the worker asks whether the box stands on its end (y / n and Enter, or
//     `btrl hw judge yes|no --robot ID`); the answer decides success.
//
// Thread safety: Prepare/BeginEpisode/EndEpisode from the episode thread; a monitor thread of its
// own watches the bridge and the abort signals.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <thread>
#include <optional>
#include <string>
#include <vector>

#include "core/common/clock.h"
#include "core/common/status.h"
#include "services/common/dds.h"
#include "workers/robot/dds_bridge.h"
#include "workers/rollout/task.h"

namespace btrl::worker {

struct HardwareOptions {
  std::string robot_id;                   // the bridge's robot id (--robot)
  // Older states are refused and silence past it aborts the episode. 100 ms: at 50 ms gaps of
  // 51-55 ms between arrivals aborted 3 of ~20 episodes on a loaded 2-core host (robot-sim and the
  // whole service on it); a 1 kHz driver misses 100 samples before this trips.
  int64_t max_state_age_micros = 100000;
  std::string signal_dir;                 // empty: $BTRL_HW_DIR, else /tmp/btrl-hw
  bool confirm_on_stdin = true;           // a line on stdin confirms a placement
  double placement_timeout_s = 10;        // the robot must acknowledge a box placement this fast
};

// The directory `btrl hw ready|abort` and the worker agree on.
std::string HardwareSignalDir(const std::string& configured);

class HardwareSession {
 public:
  // Opens the bridge on its own participant; `stop` (the process's) aborts waits and episodes.
  static StatusOr<std::unique_ptr<HardwareSession>> Open(const HardwareOptions& options, const dds::DdsOptions& dds,
                                                         const std::string& worker_id, const std::atomic<bool>* stop);
  ~HardwareSession();

  // The task names this worker serves (announced in its WorkerStatus).
  std::vector<std::string> tasks() const;
  // The run's task with worlds on this session's robot; an error for a task it does not serve.
  StatusOr<std::unique_ptr<rollout::Task>> MakeTask(const rollout::TaskOptions& options);

  // Marks the start of an assignment: `cancel` is raised on an abort; `what` names it for the
  // operator ("run 3 training episode 7").
  void BeginEpisode(std::atomic<bool>* cancel, std::string what);
  // The abort's reason if the episode was aborted; stops the monitoring and prints the outcome.
  // An episode that ended by itself because the bridge fell silent (the tree saw it before the
  // monitor did: `reason` says so, or the bridge is silent now) counts as aborted too.
  std::optional<std::string> EndEpisode(const std::string& outcome, const std::string& reason);

  // The world's prepare step (PivotingHardware::prepare): bridge alive, operator prompt and
  // confirmation, box placement acknowledged.
  Status Prepare(double length);

  robot::BridgeRobot& robot() { return bridge_->robot(); }
  // The process's stop flag (SIGINT/SIGTERM), once known: raised, it aborts the running episode
  // and any wait. May be called while the monitor runs.
  void set_stop(const std::atomic<bool>* stop) { stop_.store(stop); }

 private:
  HardwareSession(const HardwareOptions& o, const std::atomic<bool>* stop) : options_(o), stop_(stop) {}
  bool StopRequested() const {
    const std::atomic<bool>* s = stop_.load();
    return s != nullptr && s->load();
  }
  void Monitor();
  bool Stopping() const { return quit_.load() || StopRequested(); }
  bool ConsumeSignal(const char* suffix);
  bool StdinLine();
  // One line from stdin without blocking (without its newline), nullopt if none is complete.
  std::optional<std::string> StdinText();
  // PivotingHardware::operator_judge: the robot holds; the operator says whether the box stands.
  std::optional<bool> Judge();
  void Abort(const std::string& reason);
  // How far from the start the finger may be when the robot acknowledges a placement [m].
  static constexpr double kStartTolerance = 0.005;

  HardwareOptions options_;
  std::atomic<const std::atomic<bool>*> stop_;
  SteadyClock clock_;
  std::unique_ptr<robot::DdsBridge> bridge_;
  std::string signal_dir_;
  bool stdin_open_ = true;
  std::atomic<bool> quit_{false};
  std::thread monitor_;

  std::mutex mu_;
  std::atomic<bool>* cancel_ = nullptr;  // the running episode's, under mu_
  std::string what_;
  std::optional<std::string> abort_reason_;
  bool in_episode_ = false;
  bool running_ = false;  // prepared: the robot moves for the episode now
  int64_t episode_start_ = 0;
};

}  // namespace btrl::worker
