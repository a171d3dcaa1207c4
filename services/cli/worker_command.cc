// `btrl worker`: runs assigned episodes (workers/app); with --hardware, on a robot behind the
// robot bridge with an operator (workers/app/hardware_session.h, docs/robot-bridge.md).
#include "services/cli/commands.h"
#include "services/cli/service_flags.h"
#include "services/common/process.h"
#include "workers/app/worker_service.h"

namespace btrl::cli {

int WorkerCommand(const std::vector<std::string>& args) {
  worker::WorkerOptions o;
  bool hardware = false, no_stdin = false;
  worker::HardwareOptions hw;
  double max_age_ms = hw.max_state_age_micros / 1e3;
  Flags f("worker");
  f.String("id", &o.worker_id, "this worker's id (default <host>/worker-<pid>); unique in a sweep");
  f.Double("action-timeout", &o.action_timeout_s, "seconds to wait for the learner's answer before the episode fails");
  bool no_local_channel = false;
  f.Bool("no-local-channel", &no_local_channel,
         "send every action request over DDS, also to a learner on this host (default: those over a Unix socket)");
  f.Bool("hardware", &hardware, "a hardware worker: runs only hardware tasks (pivoting-hw) on the robot named by --robot");
  f.String("robot", &hw.robot_id, "with --hardware: the robot bridge's id (topics rt/btrl/robot/<id>/..., e.g. btrl robot-sim --robot-id)");
  f.Double("bridge-max-age-ms", &max_age_ms, "with --hardware: a robot state older than this is refused and aborts the episode");
  f.String("hw-signal-dir", &hw.signal_dir, "with --hardware: where `btrl hw ready|abort` leave their signals (default $BTRL_HW_DIR or /tmp/btrl-hw)");
  f.Bool("no-stdin", &no_stdin, "with --hardware: do not read confirmations from stdin (only `btrl hw ready`)");
  AddDdsFlags(f, &o.dds);
  if (auto exit_code = f.ParseCommandLine(args)) return *exit_code;
  if (!f.positional().empty()) return Fail("worker", "unexpected argument '" + f.positional()[0] + "'", 2);
  o.local_channel = !no_local_channel;
  if (hardware) {
    if (hw.robot_id.empty()) return Fail("worker", "--hardware needs --robot ID", 2);
    if (!(max_age_ms > 0)) return Fail("worker", "--bridge-max-age-ms must be > 0", 2);
    hw.max_state_age_micros = static_cast<int64_t>(max_age_ms * 1e3);
    hw.confirm_on_stdin = !no_stdin;
    o.hardware = hw;
  } else if (!hw.robot_id.empty()) {
    return Fail("worker", "--robot needs --hardware", 2);
  }
  static std::atomic<bool> stop{false};
  service::StopOnSignals(&stop);
  auto w = worker::WorkerService::Create(o);
  if (!w.ok()) return FailWith("worker", w.status());
  Status st = (*w)->Run(&stop);
  return st.ok() ? 0 : FailWith("worker", st);
}

}  // namespace btrl::cli
