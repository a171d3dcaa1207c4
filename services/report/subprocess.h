// RunProgram: runs an external program (the report's plotting tool) to completion in a given
// directory, with its stdout and stderr appended to a log file, and returns its exit status.
//
// Errors: kNotFound when the program could not be started (not on PATH / not executable: the
// child exits with 127 before running it), kInternal when fork or the log file fails. A program
// that ran and failed is not an error here: its exit code is returned.
//
// Thread safety: forks; call from one thread at a time.
#pragma once

#include <string>
#include <vector>

#include "core/common/status.h"

namespace btrl::report {

// argv[0] is looked up on PATH. Returns the exit code (128 + signal when killed by a signal).
StatusOr<int> RunProgram(const std::vector<std::string>& argv, const std::string& cwd,
                         const std::string& log_path);

}  // namespace btrl::report
