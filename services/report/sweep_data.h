// SweepData: everything the report shows about one sweep or several, read once from a results
// database — each sweep and its config, every run with its status, validation result and learning
// curve, and the runs the configs say should exist — plus the rules that group runs into the
// paper's cells. Several sweeps make one report when a table's columns or rows were run apart
// (Table 1's BT-SAC column, its validation-set rows and flat SAC's column are separate configs, as
// are Table 2's three training sets); they must share one task, since a table and its figures are
// of one task.
//
// "Trained on the validation set" (the paper's Table 1 bottom row) is not a column of the schema
// (storage/schema.h, version 1). A run counts as trained on the validation set when its stored
// training contexts are exactly its stored validation contexts (same count, same values in the
// same order), or when its method name ends in "-on-validation" (stripped for display and
// grouping: "bt-sac-on-validation" is BT-SAC's validation row). Both rules read only stored
// data, so no schema change is needed.
//
// Pivoting (pivoting-sim, pivoting-hw) runs train on a named set of 4 boxes (Table 2's rows), which
// is not a column of the schema either. A run's training set is the named set
// (tasks::pivoting::TrainingSets) whose 4 lengths its stored training contexts are, in any order;
// failing that (no contexts stored, or other ones), its sweep config's training_set; when that is
// unset or the config does not parse, pi_i, the task's default. Sweeps of the three sets therefore
// report together as one table.
//
// Expected seeds: a cell of a config's grid (methods x num_contexts x num_actions) expects that
// config's num_seeds seeds (the largest, if two sweeps' grids share the cell); any other cell (a
// validation-set variant, or every cell when the config does not parse) expects seed indices
// 0 .. its largest stored seed index, so a gap shows.
//
// Thread safety: values; LoadSweep uses the reader for its duration.
#pragma once

#include <cstdint>
#include <map>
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
  std::string training_set;    // pivoting tasks: pi_i | pi_es | pi_el (see above); others: empty
  auto operator<=>(const CellKey&) const = default;
};

// The final deterministic evaluation of a finished run, over its validation contexts.
struct RunValidation {
  int num_validation = 0;  // validation contexts evaluated
  double mean_return = 0;  // mean unscaled return over them
  int collisions = 0;      // contexts whose evaluation episode ended in "collision"
  int successes = 0;
  std::vector<storage::EvaluationRow> rows;  // as stored, ordered by context_idx
};

struct RunData {
  storage::RunInfo info;
  CellKey cell;
  std::optional<RunValidation> validation;  // only for a finished run with evaluation rows
  // Why a finished run's evaluation rows do not count, "finished with 12 of 16 boxes evaluated":
  // a pivoting run's must be exactly the 16 boxes (context_idx 0 .. 15 once each, each row's
  // context the box's length to 1e-6 m). Empty otherwise. Such a run is a missing seed
  // everywhere (Table 2, the learning curves, the notes), never a run that failed its boxes.
  std::string evaluation_problem;
  std::vector<storage::CurveRow> curve;     // ordered by episode
  std::optional<double> wall_seconds;       // finished_at - started_at (the last attempt only)
};

// One sweep of the report, as stored.
struct SweepPart {
  storage::SweepInfo sweep;
  // The stored config when it parses and validates; config_problem says why not otherwise.
  std::optional<config::SweepConfig> config;
  std::string config_problem;
  // The commit that produced the sweep: the scheduler's commit stamp on the stored config text
  // (core/common/commit_stamp.h; schema version 1 has no column for it), or else the first
  // "# commit: <rev>" comment line of the config itself; empty when neither is there.
  std::string commit;
  int expected_runs = 0;  // runs the config expands to (0 without a config)
};

struct SweepData {
  std::vector<SweepPart> sweeps;  // in the order they were asked for
  std::vector<RunData> runs;      // sweep by sweep, each ordered as ResultReader::Runs
  std::vector<CellKey> expected_cells;  // the configs' grids, in their order, without repeats
  std::map<CellKey, int> expected_seeds;  // seeds per cell of expected_cells

  // Seeds a cell expects (see the header comment).
  int ExpectedSeeds(const CellKey& cell) const;
  // The runs of a cell, in seed order.
  std::vector<const RunData*> RunsOf(const CellKey& cell) const;
  // Every cell with a run or expected by the config, sorted (task, method, n, K, validation,
  // training set).
  std::vector<CellKey> Cells() const;
  // The task of the report (LoadSweeps makes it one): the first cell's; empty without cells.
  std::string Task() const;
};

// Reads sweep `sweep` (kNotFound "sweep 7 does not exist" if absent).
StatusOr<SweepData> LoadSweep(storage::ResultReader& reader, int64_t sweep);
// Reads the sweeps into one report: kInvalidArgument for none, a repeat, or sweeps of different
// tasks ("sweep 3 is of task obstacle2d-forbidden, sweep 1 of obstacle2d: report them apart");
// kNotFound for an unknown id.
StatusOr<SweepData> LoadSweeps(storage::ResultReader& reader, const std::vector<int64_t>& sweeps);

// "sweep 3 (fig4b)"; for several, "sweeps 1 (table1), 2 (table1-validation)".
std::string SweepText(const SweepPart& part);
std::string SweepsText(const SweepData& data);

// "2025-05-20T14:03:07.123Z" -> seconds since the epoch; nullopt for empty or malformed text.
std::optional<double> ParseUtcTime(const std::string& iso);

// The method name as the paper prints it: bt-sac -> BT-SAC, sac -> SAC, bt-bo -> BT-BO,
// bt-sac-episode -> BT-SAC (episode-based); anything else unchanged.
std::string MethodLabel(const std::string& method);
// MethodLabel with a pivoting cell's training set: "BT-SAC (pi_es)"; for other cells MethodLabel.
std::string MethodAndSetLabel(const CellKey& cell);

// "BT-SAC, n = 5, K = 3" (+ " (trained on the validation set)"; + ", training set pi_es" for a
// pivoting cell).
std::string CellTitle(const CellKey& cell);

// pivoting-sim and pivoting-hw: the tasks of Table 2, with named training sets.
bool IsPivotingTask(const std::string& task);

// Canonical method order for columns and legends: bt-sac, sac, bt-bo, bt-sac-episode, then others
// by name.
int MethodRank(const std::string& method);
// Canonical training-set order for Table 2's rows and the pivoting figure's panels: pi_i, pi_es,
// pi_el (tasks::pivoting::TrainingSets order), then others.
int TrainingSetRank(const std::string& training_set);

}  // namespace btrl::report
