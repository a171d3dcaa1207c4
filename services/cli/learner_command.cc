// `btrl learner`: hosts runs on learner slots (services/learner).
#include "services/cli/commands.h"
#include "services/cli/service_flags.h"
#include "services/common/process.h"
#include "services/learner/learner_service.h"

namespace btrl::cli {

int LearnerCommand(const std::vector<std::string>& args) {
  learner::LearnerOptions o;
  Flags f("learner");
  f.String("id", &o.learner_id, "this learner's id (default <host>/learner-<pid>)");
  f.Int("slots", &o.slots, "runs trained at once, one thread each (0: one per core)");
  bool no_local_channel = false;
  f.Bool("no-local-channel", &no_local_channel,
         "answer every action request over DDS, also a worker's on this host (default: those over a Unix socket)");
  AddDdsFlags(f, &o.dds);
  if (auto exit_code = f.ParseCommandLine(args)) return *exit_code;
  if (!f.positional().empty()) return Fail("learner", "unexpected argument '" + f.positional()[0] + "'", 2);
  o.local_channel = !no_local_channel;
  static std::atomic<bool> stop{false};
  service::StopOnSignals(&stop);
  auto l = learner::LearnerService::Create(o);
  if (!l.ok()) return FailWith("learner", l.status());
  Status st = (*l)->Run(&stop);
  return st.ok() ? 0 : FailWith("learner", st);
}

}  // namespace btrl::cli
