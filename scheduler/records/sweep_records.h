// The rows a sweep starts with: the sweep (its config text verbatim after the commit stamp of the
// build that recorded it, core/common/commit_stamp.h) and one run row per expanded
// cell, each with the seeds JSON of its random streams (rollout::DeriveSeeds), written the same
// way by the scheduler (`btrl sweep launch`) and by `btrl train --db` (a one-run sweep). No DDS.
//
// Thread safety: as the ResultStore passed in.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "services/config/run_spec.h"
#include "storage/result_store.h"

namespace btrl::scheduler {

struct SweepRows {
  int64_t sweep = 0;
  std::vector<int64_t> runs;  // in the order of the specs
};

// Creates the sweep row and its runs' rows. Callers check every cell builds first, so a bad cell
// never leaves a half-made sweep.
StatusOr<SweepRows> RecordSweep(storage::ResultStore* store, const std::string& name,
                                const std::string& config_text, const std::vector<config::RunSpec>& specs);

}  // namespace btrl::scheduler
