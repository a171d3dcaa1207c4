#include "services/config/run_spec.h"

#include "services/config/sweep_config.h"

namespace btrl::config {

StatusOr<std::vector<RunSpec>> ExpandRuns(const SweepConfig& config) {
  BTRL_RETURN_IF_ERROR(ValidateSweepConfig(config));
  const SweepConfig c = WithDefaults(config);
  std::vector<RunSpec> runs;
  for (const std::string& method : c.methods()) {
    for (const int n : c.num_contexts()) {
      for (const int k : c.num_actions()) {
        for (int s = 0; s < c.num_seeds(); ++s) {
          runs.push_back({c.task(), method, n, k, s, c.base_seed() + s});
        }
      }
    }
  }
  return runs;
}

}  // namespace btrl::config
