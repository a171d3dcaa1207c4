// The parts of checkpoint::LearnerState every Learner shares: random streams, and the learner's
// ReplayTable as checkpoints keep it — the table's bookkeeping (ReplayState, rate limiter
// counters, last key) in the state and its rows as bytes for the replay log beside the checkpoint
// (storage/). One row is the float32 fields (obs, action, reward, next_obs) little-endian, then
// one terminal byte.
//
// Thread safety: functions over the caller's table.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "core/common/random.h"
#include "core/common/status.h"
#include "core/rl/replay_table.h"
#include "idl/checkpoint.pb.h"

namespace btrl::train {

void SaveRng(const Rng& r, checkpoint::RngState* out);
// DataLoss naming `what` when the state is malformed.
Status LoadRng(const checkpoint::RngState& s, Rng* r, const std::string& what);

// Writes the table's bookkeeping into `state` (replay, limiter_*, last_key_*).
void CaptureReplayTable(const rl::ReplayTable& table, checkpoint::LearnerState* state);
// Rows [from, to) (insertion indices, among the live rows).
std::string SerializeReplayRows(const rl::ReplayBuffer& buffer, int64_t from, int64_t to);
// Restores the table from `state`'s bookkeeping and the live rows [max(0, total - capacity), total)
// in SerializeReplayRows layout. DataLoss on a shape or row-count mismatch (the table is then undefined;
// the caller discards its learner).
Status RestoreReplayTable(const checkpoint::LearnerState& state, std::string_view rows,
                          rl::ReplayTable* table);

}  // namespace btrl::train
