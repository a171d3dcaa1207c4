// The values written to and read from the results database (storage/schema.h has the tables):
// one struct per row kind, plain data with no SQLite types, so callers (the trainer, the CLI,
// report code) need not link SQLite.
//
// Units: returns are unscaled episode returns (SPEC.md §3); steps are way-points; times are
// milliseconds. Outcomes are tasks::OutcomeName() strings ("success", "collision", ...); the
// aggregate views count the value "collision".
// Thread safety: values.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace btrl::storage {

// Which context set of a run. PERSISTED as contexts.kind = 'training' | 'validation'.
enum class ContextSetKind { kTraining, kValidation };
std::string_view ContextSetKindName(ContextSetKind k);

// The identity of a run (one cell of a sweep) and the seeds it derives its streams from.
// (sweep_id, task, method, num_contexts, num_actions, seed_index) is unique in a database.
struct RunRecord {
  int64_t sweep_id = 0;
  std::string task;        // obstacle2d | obstacle2d-forbidden | ...
  std::string method;      // bt-sac | bt-sac-episode | sac
  int num_contexts = 0;    // training contexts
  int num_actions = 0;     // K, parameterised actions in the tree
  int seed_index = 0;      // 0 .. num_seeds - 1
  int64_t seed = 0;        // the run's seed (base_seed + seed_index)
  std::string seeds_json;  // the derived stream seeds, a JSON object written by the trainer
};

// One training episode.
struct EpisodeRow {
  int episode = 0;            // 0-based training episode index
  int context_idx = 0;        // index into the run's training contexts
  double episode_return = 0;  // unscaled
  std::string outcome;        // tasks::OutcomeName
  int steps = 0;              // way-points
  int transitions = 0;        // transitions added to the replay buffer
  std::string worker;         // the process that ran it (workers.name)
  double wall_ms = 0;         // wall time of the episode
};

// One learning-curve point: the deterministic policy on every training context after `episode`
// training episodes (SPEC.md §3).
struct CurveRow {
  int episode = 0;
  double mean_return = 0;
  int collisions = 0;
  int successes = 0;
};

// The final deterministic evaluation on one validation context.
struct EvaluationRow {
  int context_idx = 0;
  std::vector<double> context;  // the context values (obstacle2d: h_o, w_o, x_o)
  double episode_return = 0;
  std::string outcome;
  int steps = 0;
};

// Everything one checkpoint commits, atomically (ResultStore::CommitCheckpoint).
// Convention: a checkpoint at `episode` E is taken after E training episodes; it covers the
// episode rows [E_prev, E) and the curve points (E_prev, E] (the curve point at E is evaluated at
// the end of episode E - 1), where E_prev is the previous checkpoint's episode (for the first
// checkpoint: episodes [0, E) and curve points [0, E]).
struct CheckpointWrite {
  int episode = 0;
  std::string state;                // serialized btrl.checkpoint.TrainerCheckpoint (opaque here)
  std::vector<EpisodeRow> episodes;
  std::vector<CurveRow> curve;
  // Replay rows [replay_first_row, replay_first_row + replay_num_rows), as bytes (replay_data has
  // replay_num_rows rows of equal size). They must continue the rows already stored: first_row is
  // the previous checkpoint's replay_total_rows, or later when the rows in between are dead
  // (older than replay_total_rows - replay_capacity).
  int64_t replay_first_row = 0;
  int64_t replay_num_rows = 0;
  std::string replay_data;
  int64_t replay_total_rows = 0;  // rows ever added at this checkpoint (ReplayBuffer::total_added)
  int64_t replay_capacity = 0;    // the buffer's capacity: only the newest this many rows are live
};

// A checkpoint as stored: its state verified against its checksum.
struct StoredCheckpoint {
  int episode = 0;
  std::string state;
  int64_t replay_rows = 0;      // replay rows ever added at this checkpoint
  int64_t replay_capacity = 0;  // live rows: [max(0, replay_rows - replay_capacity), replay_rows)
};

}  // namespace btrl::storage
