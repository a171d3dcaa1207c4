// btrl: the command line of the btrl experiment service.
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/rl/math_setup.h"
#include "services/cli/commands.h"

namespace {

constexpr const char* kUsage =
    "usage: btrl <command> [flags]   (btrl <command> --help for its flags)\n"
    "commands:\n"
    "  train     train one run (task, method, training contexts, seed) and evaluate it\n"
    "  rollout   run one episode of a task for a context and a parameter vector theta\n"
    "  bench     print the performance figures (SAC updates/s, rollouts, replay memory)\n"
    "  config    validate a sweep config file and list the runs it expands into\n"
    "  export    write a tree stock BehaviorTree.CPP loads (learnable ports as entries or theta)\n"
    "  query     results database: sweeps, runs, curves, evals, episodes, aggregates (read-only)\n"
    "  sql       one read-only SQL statement on a results database\n"
    "  db        results database maintenance: check, backup, migrate\n";

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "help") == 0) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  btrl::rl::ConfigureLearnerMath();
  const std::string command = argv[1];
  std::vector<std::string> args(argv + 2, argv + argc);
  if (command == "train") return btrl::cli::TrainCommand(args);
  if (command == "rollout") return btrl::cli::RolloutCommand(args);
  if (command == "bench") return btrl::cli::BenchCommand(args);
  if (command == "config") return btrl::cli::ConfigCommand(args);
  if (command == "export") return btrl::cli::ExportCommand(args);
  if (command == "query") return btrl::cli::QueryCommand(args);
  if (command == "sql") return btrl::cli::SqlCommand(args);
  if (command == "db") return btrl::cli::DbCommand(args);
  std::fprintf(stderr, "btrl: unknown command '%s'\n%s", command.c_str(), kUsage);
  return 2;
}
