// btrl-ml: the commands of btrl that link LibTorch (train, bench, learner). `btrl` execs this
// binary for them; run it directly only to bypass that step.
#include <cstdio>
#include <string>
#include <vector>

#include "core/rl/math_setup.h"
#include "services/cli/commands.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fputs("usage: btrl-ml train|bench|learner [flags]\n", stderr);
    return 2;
  }
  btrl::rl::ConfigureLearnerMath();
  const std::string command = argv[1];
  std::vector<std::string> args(argv + 2, argv + argc);
  if (command == "train") return btrl::cli::TrainCommand(args);
  if (command == "bench") return btrl::cli::BenchCommand(args);
  if (command == "learner") return btrl::cli::LearnerCommand(args);
  std::fprintf(stderr, "btrl-ml: unknown command '%s' (the others are in btrl)\n", command.c_str());
  return 2;
}
