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

// btrl export --tree FILE [--theta ...]: a tree stock BehaviorTree.CPP loads (export_command.cc).
int ExportCommand(const std::vector<std::string>& args);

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

// Fail() with the exit code a status calls for: 2 for bad input (kInvalidArgument, kNotFound,
// kAlreadyExists), 1 for anything else.
int FailWith(const std::string& command, const Status& s);

}  // namespace btrl::cli
