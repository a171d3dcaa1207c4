// Test helpers: checkpoints with deterministic, checkable contents. Replay row k of a fixture
// run is row_bytes bytes that depend only on (k, byte index), so a reader can verify any rows it
// reads back; the state of the checkpoint at episode E depends only on (E, size).
//
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <string>

#include "storage/rows.h"

namespace btrl::storage::testing {

inline constexpr int kFixtureRowBytes = 61;  // obstacle2d BT-SAC: (2 * 6 + 2 + 1) floats + 1 byte

// Rows [first, first + n) in the fixture layout.
std::string FixtureReplayRows(int64_t first, int64_t n, int row_bytes = kFixtureRowBytes);
// The fixture state of the checkpoint at `episode`.
std::string FixtureState(int episode, size_t bytes);

// A checkpoint at `episode` following one at `prev_episode` (-1: none) whose replay ended at
// `prev_rows`: episode rows [max(prev_episode, 0), episode), curve points every 20 episodes in
// (prev_episode, episode], and `new_rows` replay rows. Capacity 1e6 unless given.
CheckpointWrite FixtureCheckpoint(int prev_episode, int episode, int64_t prev_rows, int64_t new_rows,
                                  size_t state_bytes, int64_t capacity = 1000000);

}  // namespace btrl::storage::testing
