#include <cstdio>

#include "services/cli/commands.h"

namespace btrl::cli {

int Fail(const std::string& command, const std::string& message, int code) {
  std::fprintf(stderr, "btrl %s: error: %s\n", command.c_str(), message.c_str());
  return code;
}

}  // namespace btrl::cli
