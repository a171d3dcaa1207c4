// `btrl worker`: runs assigned episodes (workers/app).
#include "services/cli/commands.h"
#include "services/cli/service_flags.h"
#include "services/common/process.h"
#include "workers/app/worker_service.h"

namespace btrl::cli {

int WorkerCommand(const std::vector<std::string>& args) {
  worker::WorkerOptions o;
  Flags f("worker");
  f.String("id", &o.worker_id, "this worker's id (default <host>/worker-<pid>); unique in a sweep");
  f.Double("action-timeout", &o.action_timeout_s, "seconds to wait for the learner's answer before the episode fails");
  AddDdsFlags(f, &o.dds);
  if (auto exit_code = f.ParseCommandLine(args)) return *exit_code;
  if (!f.positional().empty()) return Fail("worker", "unexpected argument '" + f.positional()[0] + "'", 2);
  static std::atomic<bool> stop{false};
  service::StopOnSignals(&stop);
  auto w = worker::WorkerService::Create(o);
  if (!w.ok()) return FailWith("worker", w.status());
  Status st = (*w)->Run(&stop);
  return st.ok() ? 0 : FailWith("worker", st);
}

}  // namespace btrl::cli
