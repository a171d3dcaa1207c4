// btrl: the command line of the btrl experiment service.
//
// This binary does not link LibTorch, so the database, sweep and service commands start in
// milliseconds. Commands that train (train, bench, learner) live in `btrl-ml`, installed beside it;
// btrl runs them by exec, so users only ever type `btrl`.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "services/cli/commands.h"

namespace {

constexpr const char* kUsage =
    "usage: btrl <command> [flags]   (btrl <command> --help for its flags)\n"
    "commands:\n"
    "  up        the embedded single-host service: scheduler, learner and workers, supervised\n"
    "  sweep     launch | status | stop | resume a sweep on a running service\n"
    "  train     train one run in this process (task, method, training contexts, seed)\n"
    "  rollout   run one episode of a task for a context and a parameter vector theta\n"
    "  bench     print the performance figures (SAC updates/s, rollouts, replay memory)\n"
    "  bench-dds the DDS figures: transitions/s, action round trip, weight latency\n"
    "  config    validate a sweep config file and list the runs it expands into\n"
    "  export    write a tree stock BehaviorTree.CPP loads (learnable ports as entries or theta)\n"
    "  query     results database: sweeps, runs, curves, evals, episodes, aggregates (read-only)\n"
    "  sql       one read-only SQL statement on a results database\n"
    "  db        results database maintenance: check, backup, migrate\n"
    "  report    Table 1 or 2, Fig. 4a/4b and an index.html of one or more sweeps (read-only)\n"
    "  pki       DDS-Security: a sweep's CA, identities per role, signed permissions, revocation\n"
    "  scheduler | learner | worker   the service's processes (what `btrl up` starts);\n"
    "            `worker --hardware --robot ID` attaches a robot through the robot bridge\n"
    "  robot-sim the Bullet pivoting robot in real time behind the robot bridge (docs/robot-bridge.md)\n"
    "  hw        ready | abort | dropped | judge yes|no --robot ID: the operator's signals to a hardware worker\n";

bool IsMlCommand(const std::string& c) { return c == "train" || c == "bench" || c == "learner"; }

int ExecMl(int argc, char** argv) {
  std::error_code ec;
  auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string ml = (ec ? std::filesystem::path(".") : self.parent_path()) / "btrl-ml";
  std::vector<char*> args(argv, argv + argc);
  args[0] = const_cast<char*>(ml.c_str());
  args.push_back(nullptr);
  execv(ml.c_str(), args.data());
  std::fprintf(stderr, "btrl: cannot run %s (%s); it is built with btrl (cmake --build ... --target btrl-ml)\n",
               ml.c_str(), std::strerror(errno));
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "help") == 0) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  if (IsMlCommand(command)) return ExecMl(argc, argv);
  std::vector<std::string> args(argv + 2, argv + argc);
  if (command == "up") return btrl::cli::UpCommand(args);
  if (command == "sweep") return btrl::cli::SweepCommand(args);
  if (command == "scheduler") return btrl::cli::SchedulerCommand(args);
  if (command == "worker") return btrl::cli::WorkerCommand(args);
  if (command == "rollout") return btrl::cli::RolloutCommand(args);
  if (command == "config") return btrl::cli::ConfigCommand(args);
  if (command == "export") return btrl::cli::ExportCommand(args);
  if (command == "query") return btrl::cli::QueryCommand(args);
  if (command == "sql") return btrl::cli::SqlCommand(args);
  if (command == "db") return btrl::cli::DbCommand(args);
  if (command == "report") return btrl::cli::ReportCommand(args);
  if (command == "bench-dds") return btrl::cli::BenchDdsCommand(args);
  if (command == "pki") return btrl::cli::PkiCommand(args);
  if (command == "robot-sim") return btrl::cli::RobotSimCommand(args);
  if (command == "hw") return btrl::cli::HwCommand(args);
  std::fprintf(stderr, "btrl: unknown command '%s'\n%s", command.c_str(), kUsage);
  return 2;
}
