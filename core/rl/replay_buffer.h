// ReplayBuffer: a fixed-capacity ring of (obs, action, reward, next_obs, terminal) transitions for
// off-policy learning, stored compactly (float32 rows in chunks allocated as the buffer fills, so a
// short run does not pay for a 1e6 capacity) and sampled uniformly with replacement, as SB3 does.
//
// `terminal` means the episode really ended there (collision, success, BT failure): the target does
// not bootstrap. A time-limit truncation is stored with terminal = false (SB3's
// handle_timeout_termination), so the learner bootstraps from next_obs.
//
// Rewards are stored unscaled; the learner applies its reward_scale.
// Thread safety: none; one writer/sampler (the learner thread).
#pragma once

#include <ATen/ATen.h>

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/common/random.h"
#include "core/common/status.h"

namespace btrl::rl {

// A sampled minibatch, laid out for SacLearner::Update.
struct SacBatch {
  at::Tensor obs_pair;  // [2B, obs_dim]: rows [0, B) observations, rows [B, 2B) next observations
  at::Tensor action;    // [B, action_dim], in [-1, 1]
  at::Tensor reward;    // [B], unscaled
  at::Tensor terminal;  // [B], 1.0 where the transition ended the episode, else 0.0
  int64_t batch_size() const { return action.size(0); }
};

class ReplayBuffer {
 public:
  ReplayBuffer(int obs_dim, int action_dim, int64_t capacity);

  int obs_dim() const { return obs_dim_; }
  int action_dim() const { return action_dim_; }
  int64_t capacity() const { return capacity_; }
  int64_t size() const { return std::min(total_added_, capacity_); }
  int64_t total_added() const { return total_added_; }

  // Rejects non-finite values (the buffer is left unchanged).
  Status Add(std::span<const float> obs, std::span<const float> action, float reward,
             std::span<const float> next_obs, bool terminal);

  // Fills *out (reallocated only when the batch size changes) with `batch` uniform draws with
  // replacement. Requires size() > 0.
  void Sample(int64_t batch, Rng& rng, SacBatch* out) const;

  // One stored row: obs, action, reward, next_obs as floats, then the terminal flag.
  int64_t floats_per_row() const { return 2 * obs_dim_ + action_dim_ + 1; }
  int64_t bytes_per_transition() const { return floats_per_row() * 4 + 1; }
  // Bytes held by transition storage (excludes the object itself).
  int64_t allocated_bytes() const;

  // Raw access for checkpoints: the row written by the k-th Add (k < total_added, and among the
  // last capacity rows).
  void ReadRow(int64_t k, float* row_floats, bool* terminal) const;
  // Restores a buffer state: Clear(), then WriteRow for the surviving rows, then SetTotalAdded.
  // Row k lives in ring slot k % capacity, so a restored buffer samples exactly as the original.
  void Clear();
  void WriteRow(int64_t k, const float* row_floats, bool terminal);
  void SetTotalAdded(int64_t n) { total_added_ = n; }

 private:
  static constexpr int64_t kChunkRowsLog2 = 16;
  static constexpr int64_t kChunkRows = int64_t{1} << kChunkRowsLog2;
  struct Chunk {
    std::unique_ptr<float[]> rows;
    std::unique_ptr<uint8_t[]> terminal;
    int64_t nrows;
  };
  float* RowPtr(int64_t slot);
  const float* RowPtr(int64_t slot) const;
  void EnsureSlot(int64_t slot);

  int obs_dim_, action_dim_;
  int64_t capacity_;
  int64_t total_added_ = 0;
  std::vector<Chunk> chunks_;
};

}  // namespace btrl::rl
