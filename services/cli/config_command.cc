// `btrl config FILE`: reads a sweep config (protobuf text format, idl/sweep_config.proto),
// validates it — errors name file:line:column or the field and what is allowed — and prints the
// runs it expands into, with the options each trains with, so a sweep can be checked before it
// is launched.
#include <cstdio>

#include "services/cli/commands.h"
#include "services/cli/flags.h"
#include "services/config/run_spec.h"
#include "services/config/sweep_config.h"
#include "services/train/run_options.h"

namespace btrl::cli {

int ConfigCommand(const std::vector<std::string>& args) {
  bool canonical = false;
  Flags f("config", "config FILE [flags]");
  f.Bool("canonical", &canonical, "also print the config with every default filled in");
  if (auto exit_code = f.ParseCommandLine(args)) return *exit_code;
  if (f.positional().size() != 1) return Fail("config", "give one sweep config file", 2);
  auto loaded = config::LoadSweepConfig(f.positional()[0]);
  if (!loaded.ok()) return FailWith("config", loaded.status());
  auto runs = config::ExpandRuns(loaded->config);
  if (!runs.ok()) return FailWith("config", runs.status());
  std::printf("%s: ok, %zu runs\n", f.positional()[0].c_str(), runs->size());
  for (const config::RunSpec& r : *runs) {
    auto o = train::TrainOptionsFor(loaded->config, r);
    if (!o.ok()) return FailWith("config", o.status());
    std::printf("run task=%s method=%s contexts=%d K=%d seed_index=%d seed=%lld episodes=%d\n",
                r.task.c_str(), r.method.c_str(), r.num_contexts, r.num_actions, r.seed_index,
                static_cast<long long>(r.seed), o->episodes);
  }
  if (canonical) std::printf("\n%s", config::ToText(loaded->config).c_str());
  return 0;
}

}  // namespace btrl::cli
