// SweepData: everything the report shows about one sweep, read once from a results database —
// the sweep and its config, every run with its status, validation result and learning curve, and
// the runs the config says should exist — plus the rules that group runs into the paper's cells.
//
// "Trained on the validation set" (the paper's Table 1 bottom row) is not a column of the schema
// (storage/schema.h, version 1). A run counts as trained on the validation set when its stored
// training contexts are exactly its stored validation contexts (same count, same values in the
// same order), or when its method name ends in "-on-validation" (stripped for display and
// grouping: "bt-sac-on-validation" is BT-SAC's validation row). Both rules read only stored
// data, so no schema change is needed.
//
// Expected seeds: a cell of the config's grid (methods x num_contexts x num_actions) expects
// num_seeds seeds; any other cell (a validation-set variant, or every cell when the config does
// not parse) expects seed indices 0 .. its largest stored seed index, so a gap shows.
//
// Thread safety: values; LoadSweep uses the reader for its duration.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "idl/sweep_config.pb.h"
#include "storage/result_reader.h"

namespace btrl::report {

// Which cell of the paper's tables and figures a run belongs to.
struct CellKey {
  std::string task;
  std::string method;  // the method with any "-on-validation" suffix removed
  int num_contexts = 0;
  int num_actions = 0;  // K
  bool on_validation = false;  // trained on the validation set
  auto operator<=>(const CellKey&) const = default;
};

// The final deterministic evaluation of a finished run, over its validation contexts.
struct RunValidation {
  int num_validation = 0;  // validation contexts evaluated
  double mean_return = 0;  // mean unscaled return over them
  int collisions = 0;      // contexts whose evaluation episode ended in "collision"
  int successes = 0;
};

struct RunData {
  storage::RunInfo info;
  CellKey cell;
  std::optional<RunValidation> validation;  // only for a finished run with evaluation rows
  std::vector<storage::CurveRow> curve;     // ordered by episode
  std::optional<double> wall_seconds;       // finished_at - started_at (the last attempt only)
};

struct SweepData {
  storage::SweepInfo sweep;
  // The stored config when it parses and validates; config_problem says why not otherwise.
  std::optional<config::SweepConfig> config;
  std::string config_problem;
  // The commit that produced the sweep, from a "# commit: <rev>" comment line in the stored
  // config text (schema version 1 has no column for it); empty when not recorded.
  std::string commit;
  std::vector<RunData> runs;  // ordered as ResultReader::Runs
  std::vector<CellKey> expected_cells;  // the config's grid, in its order
  int num_seeds = 0;                    // the config's num_seeds (0 without a config)

  // Seeds a cell expects (see the header comment).
  int ExpectedSeeds(const CellKey& cell) const;
  // The runs of a cell, in seed order.
  std::vector<const RunData*> RunsOf(const CellKey& cell) const;
  // Every cell with a run or expected by the config, sorted (task, method, n, K, validation).
  std::vector<CellKey> Cells() const;
};

// Reads sweep `sweep` (kNotFound "sweep 7 does not exist" if absent).
StatusOr<SweepData> LoadSweep(storage::ResultReader& reader, int64_t sweep);

// "2025-05-20T14:03:07.123Z" -> seconds since the epoch; nullopt for empty or malformed text.
std::optional<double> ParseUtcTime(const std::string& iso);

// The method name as the paper prints it: bt-sac -> BT-SAC, sac -> SAC, bt-bo -> BT-BO,
// bt-sac-episode -> BT-SAC (episode-based); anything else unchanged.
std::string MethodLabel(const std::string& method);

// "BT-SAC, n = 5, K = 3" (+ " (trained on the validation set)").
std::string CellTitle(const CellKey& cell);

// Canonical method order for columns and legends: bt-sac, sac, bt-bo, bt-sac-episode, then others
// by name.
int MethodRank(const std::string& method);

}  // namespace btrl::report
