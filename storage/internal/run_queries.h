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

// Why a stored checkpoint cannot be resumed from, or "" when it can: its state must match its
// length and CRC-32C, and the replay log must hold all its live rows.
StatusOr<std::string> CheckpointProblem(Connection& conn, int64_t run, int episode,
                                        int64_t replay_rows, int64_t replay_capacity,
                                        int64_t state_bytes, int64_t state_crc,
                                        std::string_view state);

// See ResultStore::LatestCheckpoint.
StatusOr<std::optional<StoredCheckpoint>> LatestVerifiedCheckpoint(Connection& conn, int64_t run);

// See ResultStore::ReadReplayRows.
StatusOr<std::string> ReadReplayRows(Connection& conn, int64_t run, int64_t from_row, int64_t to_row);

}  // namespace btrl::storage::internal
