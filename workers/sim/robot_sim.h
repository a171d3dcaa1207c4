// RobotSim (`btrl robot-sim`): the Bullet pivoting scene (pivoting_scene.h) run in real time at
// 1 kHz behind the robot bridge (idl/dds/robot_bridge.idl, docs/robot-bridge.md) — the robot's
// side of the protocol, so a hardware worker runs against it exactly as against a robot driver.
// Every 1 ms control period it applies the newest command, stop or box placement that arrived,
// steps the scene and publishes the state; every 100 ms the status. With no command or stop for
// command_timeout_s while moving it stops by itself, as a robot driver must.
//
// Measures (percentiles over at most the last ~2 M samples): the real-time factor (simulated /
// wall time) and the jitter of the control period
// (how late each step started against its 1 ms deadline), and the command latency (the command's
// stamp -> applied; one host only: both stamps are CLOCK_MONOTONIC).
//
// Thread safety: Run() on one thread; DDS callbacks only store the newest message.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "core/common/status.h"
#include "services/common/dds.h"
#include "workers/sim/pivoting_scene.h"

namespace btrl::sim {

struct RobotSimOptions {
  dds::DdsOptions dds;
  std::string robot_id = "sim";     // topics rt/btrl/robot/<robot_id>/...
  double box_length = 0.155;        // the box placed at start [m], a dataset box
  double command_timeout_s = 0.5;   // moving, no command or stop this long: hold position (the
                                    // worker repeats the command in force every 100 ms)
  double duration_s = 0;            // 0: until stopped
  double report_every_s = 5;        // a line on stdout this often (0: only the summary)
  bool hide_box_tilt = false;       // report the box's tilt as unknown, as a robot without a camera
                                    // would (the operator judges drops and success)
  PivotingPhysics physics;
};

// Percentiles in microseconds.
struct Percentiles {
  int64_t count = 0;
  double p50 = 0, p99 = 0, max = 0;
};

struct RobotSimReport {
  int64_t steps = 0;
  double wall_s = 0;
  double real_time_factor = 0;   // simulated / wall over the whole run
  Percentiles lateness_us;       // step start - its deadline
  Percentiles step_cpu_us;       // Bullet step + publish, wall
  int64_t overruns = 0;          // steps more than 10 ms late: the schedule was reset
  Percentiles command_latency_us;  // stamp -> applied (same host)
  int64_t commands = 0, stops = 0, placements = 0, timeouts = 0, rejected = 0;
};

class RobotSim {
 public:
  static StatusOr<std::unique_ptr<RobotSim>> Create(const RobotSimOptions& options);
  ~RobotSim();
  // Runs until *stop or duration_s; prints progress lines if report_every_s > 0.
  Status Run(const std::atomic<bool>* stop);
  RobotSimReport report() const;

 private:
  class Impl;
  explicit RobotSim(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// "n p50 p99 max" of samples in microseconds.
Percentiles ComputePercentiles(std::vector<int64_t> samples);
std::string FormatReport(const RobotSimReport& r);

}  // namespace btrl::sim
