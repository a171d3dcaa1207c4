#include "storage/internal/run_queries.h"

#include <algorithm>

#include "storage/crc32c.h"

namespace btrl::storage::internal {

StatusOr<std::string> RunStatus(Connection& conn, int64_t run) {
  BTRL_ASSIGN_OR_RETURN(Statement st, conn.Cached("SELECT status FROM runs WHERE id = ?1"));
  st.Bind(1, run);
  BTRL_ASSIGN_OR_RETURN(bool row, st.Step());
  if (!row) return NotFoundError("run " + std::to_string(run) + " does not exist");
  return st.Text(0);
}

CheckpointRow CheckpointRowAt(const Statement& st) {
  return {st.Int(0), static_cast<int>(st.Int(1)), st.Int(2), st.Int(3), st.Int(4),
          static_cast<uint32_t>(st.Int(5)), st.Blob(6), st.Int(7) != 0};
}

StatusOr<std::string> CheckpointProblem(Connection& conn, const CheckpointRow& c) {
  if (static_cast<int64_t>(c.state.size()) != c.state_bytes) {
    return "its state has " + std::to_string(c.state.size()) + " bytes, " +
           std::to_string(c.state_bytes) + " were written";
  }
  if (Crc32c(c.state) != c.state_crc) return std::string("its state fails its CRC-32C");
  if (c.run_finished) return std::string();
  const int64_t lo = std::max<int64_t>(0, c.replay_rows - c.replay_capacity);
  BTRL_ASSIGN_OR_RETURN(Statement st,
                        conn.Cached("SELECT COALESCE(SUM(MIN(first_row + num_rows, ?3) - "
                                    "MAX(first_row, ?2)), 0) FROM replay_log WHERE run_id = ?1 "
                                    "AND first_row < ?3 AND first_row + num_rows > ?2"));
  st.Bind(1, c.run).Bind(2, lo).Bind(3, c.replay_rows);
  BTRL_ASSIGN_OR_RETURN(bool row, st.Step());
  const int64_t covered = row ? st.Int(0) : 0;
  if (covered != c.replay_rows - lo) {
    return "the replay log holds " + std::to_string(covered) + " of its " +
           std::to_string(c.replay_rows - lo) + " live rows";
  }
  return std::string();
}

StatusOr<std::optional<StoredCheckpoint>> LatestVerifiedCheckpoint(Connection& conn, int64_t run) {
  BTRL_RETURN_IF_ERROR(RunStatus(conn, run).status());
  // Newest first; the state blob is read only for the candidates actually checked.
  BTRL_ASSIGN_OR_RETURN(Statement st, conn.Cached(std::string(kCheckpointColumns) +
                                                  " WHERE c.run_id = ?1 ORDER BY c.episode DESC"));
  st.Bind(1, run);
  while (true) {
    BTRL_ASSIGN_OR_RETURN(bool row, st.Step());
    if (!row) return std::optional<StoredCheckpoint>();
    const CheckpointRow c = CheckpointRowAt(st);
    BTRL_ASSIGN_OR_RETURN(std::string problem, CheckpointProblem(conn, c));
    if (problem.empty()) {
      return std::optional<StoredCheckpoint>(
          StoredCheckpoint{c.episode, std::string(c.state), c.replay_rows, c.replay_capacity});
    }
    BTRL_LOG(WARNING) << conn.path() << ": checkpoint at episode " << c.episode << " of run " << run
                      << " is unusable (" << problem << "); falling back to an older one";
  }
}

StatusOr<std::string> ReadReplayRows(Connection& conn, int64_t run, int64_t from_row, int64_t to_row) {
  if (from_row < 0 || to_row < from_row) {
    return InvalidArgumentError("replay rows [" + std::to_string(from_row) + ", " +
                                std::to_string(to_row) + ") is not a range");
  }
  BTRL_RETURN_IF_ERROR(RunStatus(conn, run).status());
  std::string out;
  if (from_row == to_row) return out;
  const std::string of_run = " of run " + std::to_string(run);
  BTRL_ASSIGN_OR_RETURN(Statement st,
                        conn.Cached("SELECT first_row, num_rows, row_bytes, data_crc32c, data "
                                    "FROM replay_log WHERE run_id = ?1 AND first_row < ?3 AND "
                                    "first_row + num_rows > ?2 ORDER BY first_row"));
  st.Bind(1, run).Bind(2, from_row).Bind(3, to_row);
  int64_t next = from_row, row_bytes = 0;
  while (next < to_row) {
    BTRL_ASSIGN_OR_RETURN(bool row, st.Step());
    const int64_t first = row ? st.Int(0) : to_row;
    if (first > next) {
      return DataLossError("replay rows [" + std::to_string(next) + ", " +
                           std::to_string(std::min(first, to_row)) + ")" + of_run +
                           " are not in the replay log");
    }
    const int64_t n = st.Int(1), bytes = st.Int(2);
    const std::string_view data = st.Blob(4);
    const std::string chunk = "replay chunk at row " + std::to_string(first) + of_run;
    if (row_bytes != 0 && bytes != row_bytes) {
      return DataLossError(chunk + " has " + std::to_string(bytes) + "-byte rows, not " +
                           std::to_string(row_bytes));
    }
    row_bytes = bytes;
    if (static_cast<int64_t>(data.size()) != n * bytes) return DataLossError(chunk + " is truncated");
    if (Crc32c(data) != static_cast<uint32_t>(st.Int(3))) return DataLossError(chunk + " fails its CRC-32C");
    if (out.empty()) out.reserve((to_row - from_row) * row_bytes);
    const int64_t end = std::min(first + n, to_row);
    out.append(data.substr((next - first) * bytes, (end - next) * bytes));
    next = end;
  }
  return out;
}

}  // namespace btrl::storage::internal
