#include "storage/testing/checkpoint_fixture.h"

#include <algorithm>

namespace btrl::storage::testing {

std::string FixtureReplayRows(int64_t first, int64_t n, int row_bytes) {
  std::string out(static_cast<size_t>(n) * row_bytes, '\0');
  for (int64_t k = 0; k < n; ++k) {
    const uint64_t row = static_cast<uint64_t>(first + k);
    for (int b = 0; b < row_bytes; ++b) {
      out[k * row_bytes + b] = static_cast<char>((row * 131 + b * 7 + (row >> 8)) & 0xff);
    }
  }
  return out;
}

std::string FixtureState(int episode, size_t bytes) {
  std::string out(bytes, '\0');
  uint64_t x = 0x9e3779b97f4a7c15ULL * (static_cast<uint64_t>(episode) + 1);
  for (size_t i = 0; i < bytes; ++i) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    out[i] = static_cast<char>(x & 0xff);
  }
  return out;
}

CheckpointWrite FixtureCheckpoint(int prev_episode, int episode, int64_t prev_rows, int64_t new_rows,
                                  size_t state_bytes, int64_t capacity) {
  CheckpointWrite w;
  w.episode = episode;
  w.state = FixtureState(episode, state_bytes);
  for (int e = std::max(prev_episode, 0); e < episode; ++e) {
    w.episodes.push_back({e, e % 5, 100.0 + e, e % 7 == 0 ? "collision" : "success", 40 + e % 9, 3,
                          "worker-0", 12.5});
  }
  for (int e = prev_episode + 1; e <= episode; ++e) {
    if (e % 20 == 0) w.curve.push_back({e, 50.0 + e, e % 3, 5 - e % 3});
  }
  w.replay_first_row = prev_rows;
  w.replay_num_rows = new_rows;
  w.replay_data = FixtureReplayRows(prev_rows, new_rows);
  w.replay_total_rows = prev_rows + new_rows;
  w.replay_capacity = capacity;
  return w;
}

}  // namespace btrl::storage::testing
