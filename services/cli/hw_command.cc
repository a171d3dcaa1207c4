// `btrl hw ready|abort|dropped|judge yes|no --robot ID`: the operator's signals to a hardware
// worker from another terminal (workers/app/hardware_session.h): a file <dir>/<ID>.<signal> that
// the worker consumes. ready confirms the box the worker asked for; abort stops the running
// episode safely (the robot stops, nothing of the episode is recorded); with a robot that cannot
// see the box, dropped fails the running episode as a drop, and judge yes|no answers whether the
// box ended standing on its end.
#include <fstream>

#include "services/cli/commands.h"
#include "services/cli/flags.h"
#include "workers/app/hardware_session.h"
#include "workers/robot/dds_bridge.h"

namespace btrl::cli {

int HwCommand(const std::vector<std::string>& args) {
  std::string robot, dir;
  Flags f("hw");
  f.String("robot", &robot, "the hardware worker's robot id (its --robot)");
  f.String("signal-dir", &dir, "the worker's --hw-signal-dir (default $BTRL_HW_DIR or /tmp/btrl-hw)");
  if (auto exit_code = f.ParseCommandLine(args)) return *exit_code;
  const std::vector<std::string>& p = f.positional();
  std::string signal;
  if (p.size() == 1 && (p[0] == "ready" || p[0] == "abort" || p[0] == "dropped")) {
    signal = p[0];
  } else if (p.size() == 2 && p[0] == "judge" && (p[1] == "yes" || p[1] == "no")) {
    signal = "judge-" + p[1];
  } else {
    return Fail("hw", "usage: btrl hw ready|abort|dropped|judge yes|no --robot ID", 2);
  }
  if (Status s = robot::ValidateRobotId(robot); !s.ok()) return FailWith("hw", s);
  const std::string path = worker::HardwareSignalDir(dir) + "/" + robot + "." + signal;
  std::ofstream out(path);
  if (!out) return Fail("hw", "cannot write " + path + " (is the worker's signal directory there?)", 1);
  out << "1\n";
  return 0;
}

}  // namespace btrl::cli
