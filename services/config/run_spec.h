// RunSpec and sweep expansion: the runs (cells) a validated sweep config stands for.
//
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "idl/sweep_config.pb.h"

namespace btrl::config {

// One run of a sweep: the key of storage's runs table plus the run's seed.
struct RunSpec {
  std::string task;
  std::string method;
  int num_contexts = 0;
  int num_actions = 0;  // K
  int seed_index = 0;   // 0 .. num_seeds - 1
  int64_t seed = 0;     // base_seed + seed_index
  bool operator==(const RunSpec&) const = default;
};

// Every run of the sweep, in a stable order: by method, then training-set size, then K, then seed
// index, each in the order the config lists them. Validates the config first (ValidateSweepConfig
// errors) and applies its defaults.
StatusOr<std::vector<RunSpec>> ExpandRuns(const SweepConfig& config);

}  // namespace btrl::config
