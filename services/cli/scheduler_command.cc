// `btrl scheduler`: the sweep coordinator and results-database writer (scheduler/app).
#include "scheduler/app/scheduler_service.h"
#include "services/cli/commands.h"
#include "services/cli/service_flags.h"
#include "services/common/process.h"

namespace btrl::cli {

int SchedulerCommand(const std::vector<std::string>& args) {
  scheduler::SchedulerOptions o;
  o.db = "btrl.db";
  Flags f("scheduler");
  f.String("db", &o.db, "the results database (created if missing)");
  f.String("status-file", &o.status_file, "live status JSON for `btrl sweep status` (default <db>.status.json)");
  f.Double("worker-timeout", &o.worker_timeout_s, "seconds of silence after which a worker is gone");
  f.Int("runs-per-slot", &o.runs_per_slot, "runs placed per learner slot (one trains while another's worker simulates)");
  f.Int("train-window", &o.train_window, "training episodes of a run out at once (1 or 2: the next one's worker gets ready while one runs)");
  f.Double("learner-timeout", &o.learner_timeout_s, "seconds of silence after which a learner is gone");
  AddDdsFlags(f, &o.dds);
  if (auto exit_code = f.ParseCommandLine(args)) return *exit_code;
  if (!f.positional().empty()) return Fail("scheduler", "unexpected argument '" + f.positional()[0] + "'", 2);
  static std::atomic<bool> stop{false};
  service::StopOnSignals(&stop);
  auto s = scheduler::SchedulerService::Create(o);
  if (!s.ok()) return FailWith("scheduler", s.status());
  Status st = (*s)->Run(&stop);
  return st.ok() ? 0 : FailWith("scheduler", st);
}

}  // namespace btrl::cli
