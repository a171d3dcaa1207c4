// `btrl robot-sim`: the Bullet pivoting scene in real time behind the robot bridge
// (workers/sim/robot_sim.h, docs/robot-bridge.md).
#include <cstdio>

#include "services/cli/commands.h"
#include "services/cli/service_flags.h"
#include "services/common/process.h"
#include "workers/sim/robot_sim.h"

namespace btrl::cli {

int RobotSimCommand(const std::vector<std::string>& args) {
  sim::RobotSimOptions o;
  double box_cm = o.box_length * 100;
  Flags f("robot-sim");
  f.String("robot-id", &o.robot_id, "the robot's id: topics rt/btrl/robot/<id>/... ([A-Za-z0-9_], default sim)");
  f.Double("box", &box_cm, "the box in the scene at start, its length in cm (a dataset box; the worker's box placement replaces it)");
  f.Double("command-timeout", &o.command_timeout_s, "seconds without a command or stop while moving before the robot holds by itself");
  f.Double("duration", &o.duration_s, "seconds to run (0: until SIGINT/SIGTERM)");
  f.Double("report-every", &o.report_every_s, "seconds between progress lines (0: only the summary)");
  f.Bool("hide-box-tilt", &o.hide_box_tilt, "report the box's tilt as unknown, as a robot that cannot see the box (the worker asks the operator)");
  AddDdsFlags(f, &o.dds);
  if (auto exit_code = f.ParseCommandLine(args)) return *exit_code;
  if (!f.positional().empty()) return Fail("robot-sim", "unexpected argument '" + f.positional()[0] + "'", 2);
  o.box_length = box_cm / 100;
  static std::atomic<bool> stop{false};
  service::StopOnSignals(&stop);
  auto s = sim::RobotSim::Create(o);
  if (!s.ok()) return FailWith("robot-sim", s.status());
  Status st = (*s)->Run(&stop);
  std::printf("robot-sim %s: summary: %s\n", o.robot_id.c_str(), sim::FormatReport((*s)->report()).c_str());
  std::fflush(stdout);
  return st.ok() ? 0 : FailWith("robot-sim", st);
}

}  // namespace btrl::cli
