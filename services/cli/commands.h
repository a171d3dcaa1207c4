// The `btrl` subcommands. Each takes its arguments (after the subcommand name) and returns the
// process exit code: 0 success, 1 a runtime failure (the message says where), 2 bad input.
#pragma once

#include <string>
#include <vector>

namespace btrl::cli {

int TrainCommand(const std::vector<std::string>& args);
int RolloutCommand(const std::vector<std::string>& args);
int BenchCommand(const std::vector<std::string>& args);

// btrl config FILE: validates a sweep config and lists the runs it expands into.
int ConfigCommand(const std::vector<std::string>& args);

// The service (scheduler/, services/learner, workers/app) and its clients.
int UpCommand(const std::vector<std::string>& args);         // btrl up
int SweepCommand(const std::vector<std::string>& args);      // btrl sweep launch|status|stop|resume
int SchedulerCommand(const std::vector<std::string>& args);  // btrl scheduler
int LearnerCommand(const std::vector<std::string>& args);    // btrl learner (btrl-ml)
int WorkerCommand(const std::vector<std::string>& args);     // btrl worker
int BenchDdsCommand(const std::vector<std::string>& args);   // btrl bench-dds
int RobotSimCommand(const std::vector<std::string>& args);   // btrl robot-sim (docs/robot-bridge.md)
int HwCommand(const std::vector<std::string>& args);         // btrl hw ready|abort (a hardware worker's operator)

// btrl export --tree FILE [--theta ...]: a tree stock BehaviorTree.CPP loads (export_command.cc).
int ExportCommand(const std::vector<std::string>& args);

// btrl pki init|issue|revoke|list|check: the sweep's DDS-Security PKI (pki_command.cc).
int PkiCommand(const std::vector<std::string>& args);

// Prints "btrl <command>: error: <message>" on stderr and returns `code`.
int Fail(const std::string& command, const std::string& message, int code);

}  // namespace btrl::cli

namespace btrl {
class Status;
}  // namespace btrl

namespace btrl::cli {

// Results database commands (query_command.cc, db_command.cc).
int QueryCommand(const std::vector<std::string>& args);  // btrl query <what> [filters] [--format]
int SqlCommand(const std::vector<std::string>& args);    // btrl sql "SELECT ..."
int DbCommand(const std::vector<std::string>& args);     // btrl db check|backup|migrate
// btrl report --sweep ID --out DIR: Table 1, Fig. 4a/4b and index.html (report_command.cc).
int ReportCommand(const std::vector<std::string>& args);

// Fail() with the exit code a status calls for: 2 for bad input (kInvalidArgument, kNotFound,
// kAlreadyExists), 1 for anything else.
int FailWith(const std::string& command, const Status& s);

}  // namespace btrl::cli
