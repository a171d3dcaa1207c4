#include "storage/schema.h"

namespace btrl::storage {
namespace {

// Conventions for every table: times are UTC ISO-8601 text with milliseconds
// ("2025-05-20T14:03:07.123Z"), which sorts, reads in the sqlite3 shell and parses in pandas;
// returns are unscaled; big blobs are the last column so reading the other columns never walks
// their overflow pages; small per-run tables are WITHOUT ROWID, clustered on their key.
constexpr const char* kMigration1 = R"sql(
-- One sweep: a protobuf text SweepConfig (idl/sweep_config.proto), stored verbatim as the user
-- wrote it (or canonical text when built from `btrl train` flags).
CREATE TABLE sweeps (
  id          INTEGER PRIMARY KEY,
  name        TEXT NOT NULL,
  config_text TEXT NOT NULL,
  created_at  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  finished_at TEXT
);

-- One cell of a sweep. seeds_json: the seeds of the run's random streams, derived from `seed`
-- (services/train SeedPlan), so any run can be replayed. attempts counts MarkRunStarted calls;
-- error is the last failure; finished_at is when the run finished or failed.
CREATE TABLE runs (
  id           INTEGER PRIMARY KEY,
  sweep_id     INTEGER NOT NULL REFERENCES sweeps(id),
  task         TEXT NOT NULL,
  method       TEXT NOT NULL,
  num_contexts INTEGER NOT NULL CHECK (num_contexts >= 1),
  num_actions  INTEGER NOT NULL CHECK (num_actions >= 0),
  seed_index   INTEGER NOT NULL CHECK (seed_index >= 0),
  seed         INTEGER NOT NULL,
  seeds_json   TEXT NOT NULL,
  status       TEXT NOT NULL DEFAULT 'pending'
               CHECK (status IN ('pending', 'running', 'finished', 'failed')),
  attempts     INTEGER NOT NULL DEFAULT 0,
  error        TEXT,
  created_at   TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  started_at   TEXT,
  finished_at  TEXT,
  UNIQUE (sweep_id, task, method, num_contexts, num_actions, seed_index)
);
CREATE INDEX runs_by_cell ON runs (task, method, num_contexts, num_actions);
CREATE INDEX runs_by_status ON runs (status);

-- The context sets of a run. kind: 'training' | 'validation' (a column named "set" would need
-- quoting in every query). values_json: the context as a JSON array of numbers in the task's
-- dimension order (obstacle2d: [h_o, w_o, x_o]), shortest round-trip decimals, so the stored
-- values are bit-exact; json_extract(values_json, '$[0]') reads one dimension.
CREATE TABLE contexts (
  run_id      INTEGER NOT NULL REFERENCES runs(id),
  kind        TEXT NOT NULL CHECK (kind IN ('training', 'validation')),
  idx         INTEGER NOT NULL CHECK (idx >= 0),
  values_json TEXT NOT NULL,
  PRIMARY KEY (run_id, kind, idx)
) WITHOUT ROWID;

-- Training episodes. outcome: tasks::OutcomeName (success, collision, forbidden, timeout, ...);
-- steps: way-points; transitions: added to the replay buffer; worker: workers.name.
CREATE TABLE episodes (
  run_id         INTEGER NOT NULL REFERENCES runs(id),
  episode        INTEGER NOT NULL CHECK (episode >= 0),
  context_idx    INTEGER NOT NULL,
  episode_return REAL NOT NULL,
  outcome        TEXT NOT NULL,
  steps          INTEGER NOT NULL,
  transitions    INTEGER NOT NULL,
  worker         TEXT NOT NULL,
  wall_ms        REAL NOT NULL,
  PRIMARY KEY (run_id, episode)
) WITHOUT ROWID;

-- Learning-curve points: the deterministic policy once on every training context after
-- `episode` training episodes; mean_return is their mean, collisions/successes their counts.
CREATE TABLE curve (
  run_id      INTEGER NOT NULL REFERENCES runs(id),
  episode     INTEGER NOT NULL CHECK (episode >= 0),
  mean_return REAL NOT NULL,
  collisions  INTEGER NOT NULL,
  successes   INTEGER NOT NULL,
  PRIMARY KEY (run_id, episode)
) WITHOUT ROWID;

-- The final deterministic evaluation, one row per validation context (context_json as in
-- contexts.values_json).
CREATE TABLE evaluations (
  run_id         INTEGER NOT NULL REFERENCES runs(id),
  context_idx    INTEGER NOT NULL,
  context_json   TEXT NOT NULL,
  episode_return REAL NOT NULL,
  outcome        TEXT NOT NULL,
  steps          INTEGER NOT NULL,
  PRIMARY KEY (run_id, context_idx)
) WITHOUT ROWID;

-- Trainer checkpoints (the newest two per run are kept). state: a serialized
-- btrl.checkpoint.TrainerCheckpoint (idl/checkpoint.proto, versioned by its layout_version);
-- state_crc32c: CRC-32C of state (storage/crc32c.h). replay_rows: replay rows ever added at this
-- checkpoint; the live ones, [max(0, replay_rows - replay_capacity), replay_rows), are in
-- replay_log.
CREATE TABLE checkpoints (
  run_id          INTEGER NOT NULL REFERENCES runs(id),
  episode         INTEGER NOT NULL CHECK (episode >= 0),
  created_at      TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  replay_rows     INTEGER NOT NULL CHECK (replay_rows >= 0),
  replay_capacity INTEGER NOT NULL CHECK (replay_capacity >= 1),
  state_bytes     INTEGER NOT NULL,
  state_crc32c    INTEGER NOT NULL,
  state           BLOB NOT NULL,
  PRIMARY KEY (run_id, episode)
);

-- The replay buffer as an append-only log: each checkpoint appends the rows added since the
-- previous one, [first_row, first_row + num_rows), each row_bytes long in the trainer's replay
-- row layout (services/train/trainer_checkpoint.h). Chunks wholly older than what the kept
-- checkpoints can still hold are pruned; a finished run keeps none.
CREATE TABLE replay_log (
  run_id      INTEGER NOT NULL REFERENCES runs(id),
  first_row   INTEGER NOT NULL CHECK (first_row >= 0),
  num_rows    INTEGER NOT NULL CHECK (num_rows >= 1),
  row_bytes   INTEGER NOT NULL CHECK (row_bytes >= 1),
  data_crc32c INTEGER NOT NULL,
  data        BLOB NOT NULL,
  PRIMARY KEY (run_id, first_row)
);

-- Processes that wrote episodes (episodes.worker), with when they were first and last seen.
CREATE TABLE workers (
  name       TEXT PRIMARY KEY,
  host       TEXT NOT NULL,
  pid        INTEGER NOT NULL,
  first_seen TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')),
  last_seen  TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))
) WITHOUT ROWID;

-- The validation result of each finished run: the mean return over its validation contexts and
-- how many of them ended in a collision / a success.
CREATE VIEW run_validation AS
SELECT r.id AS run_id, r.sweep_id, r.task, r.method, r.num_contexts, r.num_actions, r.seed_index,
       COUNT(*) AS num_validation,
       AVG(e.episode_return) AS mean_return,
       SUM(e.outcome = 'collision') AS collisions,
       SUM(e.outcome = 'success') AS successes
FROM runs r JOIN evaluations e ON e.run_id = r.id
WHERE r.status = 'finished'
GROUP BY r.id;

-- The paper's Table 1: per (sweep, task, method, training contexts, K), over the finished seeds,
-- the mean and the SAMPLE standard deviation (n - 1 in the denominator, numpy's ddof=1; NULL for
-- a single seed) of the validation mean return and of the number of validation contexts with a
-- collision. Two passes (the mean first, then squared deviations from it) so the std does not
-- lose precision to cancellation. Needs SQLite's math functions (sqrt), built in since 3.35.
CREATE VIEW validation_aggregates AS
WITH cell AS (
  SELECT sweep_id, task, method, num_contexts, num_actions, COUNT(*) AS n_seeds,
         AVG(mean_return) AS mean_return, AVG(collisions) AS mean_collisions
  FROM run_validation
  GROUP BY sweep_id, task, method, num_contexts, num_actions)
SELECT c.sweep_id, c.task, c.method, c.num_contexts, c.num_actions, c.n_seeds,
       c.mean_return,
       CASE WHEN c.n_seeds > 1 THEN
         sqrt(SUM((v.mean_return - c.mean_return) * (v.mean_return - c.mean_return)) / (c.n_seeds - 1))
       END AS std_return,
       c.mean_collisions,
       CASE WHEN c.n_seeds > 1 THEN
         sqrt(SUM((v.collisions - c.mean_collisions) * (v.collisions - c.mean_collisions)) / (c.n_seeds - 1))
       END AS std_collisions
FROM cell c
JOIN run_validation v USING (sweep_id, task, method, num_contexts, num_actions)
GROUP BY c.sweep_id, c.task, c.method, c.num_contexts, c.num_actions;

-- The paper's Fig. 4: per (sweep, task, method, training contexts, K, episode), over the runs
-- that have that curve point (running runs included: n_seeds says how many), the mean and sample
-- standard deviation (as above) of the curve's mean return, and the mean collision and success
-- counts.
CREATE VIEW curve_aggregates AS
WITH point AS (
  SELECT r.sweep_id, r.task, r.method, r.num_contexts, r.num_actions, c.episode,
         c.mean_return, c.collisions, c.successes
  FROM runs r JOIN curve c ON c.run_id = r.id),
cell AS (
  SELECT sweep_id, task, method, num_contexts, num_actions, episode, COUNT(*) AS n_seeds,
         AVG(mean_return) AS mean_return
  FROM point
  GROUP BY sweep_id, task, method, num_contexts, num_actions, episode)
SELECT c.sweep_id, c.task, c.method, c.num_contexts, c.num_actions, c.episode, c.n_seeds,
       c.mean_return,
       CASE WHEN c.n_seeds > 1 THEN
         sqrt(SUM((p.mean_return - c.mean_return) * (p.mean_return - c.mean_return)) / (c.n_seeds - 1))
       END AS std_return,
       AVG(p.collisions) AS mean_collisions,
       AVG(p.successes) AS mean_successes
FROM cell c
JOIN point p USING (sweep_id, task, method, num_contexts, num_actions, episode)
GROUP BY c.sweep_id, c.task, c.method, c.num_contexts, c.num_actions, c.episode;
)sql";

// Version 2: a sweep stopped by `btrl sweep stop` stays stopped when the scheduler restarts.
constexpr const char* kMigration2 = R"sql(
-- stopped_at: when `btrl sweep stop` stopped the sweep; NULL while it runs (or after a resume).
ALTER TABLE sweeps ADD COLUMN stopped_at TEXT;
)sql";

constexpr Migration kMigrations[] = {
    {1, "sweeps, runs, contexts, episodes, curve, evaluations, checkpoints, replay_log, workers; "
        "aggregate views",
     kMigration1},
    {2, "sweeps.stopped_at (a stopped sweep survives a scheduler restart)", kMigration2},
};
static_assert(sizeof(kMigrations) / sizeof(kMigrations[0]) == kSchemaVersion,
              "one migration per schema version");

}  // namespace

std::span<const Migration> Migrations() { return kMigrations; }

}  // namespace btrl::storage
