// Reads of one run shared by the writer (ResultStore) and the readers (ResultReader, db check):
// whether the run exists, its verified newest checkpoint, and its replay rows.
//
// Thread safety: uses the connection for the duration of each call.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "core/common/status.h"
#include "storage/internal/sqlite.h"
#include "storage/rows.h"

namespace btrl::storage::internal {

// The run's status ('pending', 'running', 'finished', 'failed'); kNotFound "run 42 does not
// exist" for an unknown id.
StatusOr<std::string> RunStatus(Connection& conn, int64_t run);

// A checkpoints row as read by kCheckpointColumns (the state points into the statement's row).
struct CheckpointRow {
  int64_t run = 0;
  int episode = 0;
  int64_t replay_rows = 0, replay_capacity = 0, state_bytes = 0;
  uint32_t state_crc = 0;
  std::string_view state;
  bool run_finished = false;
};

// SELECT ... FROM checkpoints c JOIN runs r: the columns CheckpointRowAt reads; append a WHERE.
inline constexpr const char* kCheckpointColumns =
    "SELECT c.run_id, c.episode, c.replay_rows, c.replay_capacity, c.state_bytes, c.state_crc32c, "
    "c.state, r.status = 'finished' FROM checkpoints c JOIN runs r ON r.id = c.run_id";
CheckpointRow CheckpointRowAt(const Statement& st);

// Why a stored checkpoint is unusable, or "" when it is fine: its state must match its length
// and CRC-32C, and — unless the run is finished, which drops its replay log — the replay log must
// hold all its live rows.
StatusOr<std::string> CheckpointProblem(Connection& conn, const CheckpointRow& c);

// See ResultStore::LatestCheckpoint. For a finished run only the state is verified.
StatusOr<std::optional<StoredCheckpoint>> LatestVerifiedCheckpoint(Connection& conn, int64_t run);

// See ResultStore::ReadReplayRows.
StatusOr<std::string> ReadReplayRows(Connection& conn, int64_t run, int64_t from_row, int64_t to_row);

}  // namespace btrl::storage::internal
