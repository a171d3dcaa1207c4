// Test helper: runs a command-like function with stdout and stderr captured (gtest's fd
// redirection, so printf and fputs output is caught too).
//
// Thread safety: test code, one thread.
#pragma once

#include <functional>
#include <string>

namespace btrl::storage::testing {

struct CapturedRun {
  int code = 0;     // what the function returned (an exit code)
  std::string out;  // stdout
  std::string err;  // stderr
};

CapturedRun RunCapturing(const std::function<int()>& fn);

}  // namespace btrl::storage::testing
