// The `btrl` subcommands. Each takes its arguments (after the subcommand name) and returns the
// process exit code: 0 success, 1 a runtime failure (the message says where), 2 bad input.
#pragma once

#include <string>
#include <vector>

namespace btrl::cli {

int TrainCommand(const std::vector<std::string>& args);
int RolloutCommand(const std::vector<std::string>& args);
int BenchCommand(const std::vector<std::string>& args);

// Prints "btrl <command>: error: <message>" on stderr and returns `code`.
int Fail(const std::string& command, const std::string& message, int code);

}  // namespace btrl::cli
