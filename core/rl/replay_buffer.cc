#include "core/rl/replay_buffer.h"

#include <cmath>
#include <cstring>

#include "core/common/logging.h"

namespace btrl::rl {

ReplayBuffer::ReplayBuffer(int obs_dim, int action_dim, int64_t capacity)
    : obs_dim_(obs_dim), action_dim_(action_dim), capacity_(capacity) {
  BTRL_CHECK_GT(obs_dim, 0);
  BTRL_CHECK_GT(action_dim, 0);
  BTRL_CHECK_GT(capacity, 0);
}

void ReplayBuffer::EnsureSlot(int64_t slot) {
  const int64_t c = slot >> kChunkRowsLog2;
  while (static_cast<int64_t>(chunks_.size()) <= c) {
    const int64_t first = static_cast<int64_t>(chunks_.size()) * kChunkRows;
    const int64_t nrows = std::min(kChunkRows, capacity_ - first);
    Chunk chunk;
    chunk.rows = std::make_unique<float[]>(nrows * floats_per_row());
    chunk.terminal = std::make_unique<uint8_t[]>(nrows);
    chunk.nrows = nrows;
    chunks_.push_back(std::move(chunk));
  }
}

float* ReplayBuffer::RowPtr(int64_t slot) {
  return chunks_[slot >> kChunkRowsLog2].rows.get() + (slot & (kChunkRows - 1)) * floats_per_row();
}
const float* ReplayBuffer::RowPtr(int64_t slot) const {
  return chunks_[slot >> kChunkRowsLog2].rows.get() + (slot & (kChunkRows - 1)) * floats_per_row();
}

Status ReplayBuffer::Add(std::span<const float> obs, std::span<const float> action, float reward,
                         std::span<const float> next_obs, bool terminal) {
  if (static_cast<int>(obs.size()) != obs_dim_ || static_cast<int>(next_obs.size()) != obs_dim_ ||
      static_cast<int>(action.size()) != action_dim_) {
    return InvalidArgumentError("replay transition has the wrong shape");
  }
  auto finite = [](std::span<const float> v) {
    for (float x : v) {
      if (!std::isfinite(x)) return false;
    }
    return true;
  };
  if (!std::isfinite(reward)) return InvalidArgumentError("replay transition has a non-finite reward");
  if (!finite(obs) || !finite(next_obs) || !finite(action)) {
    return InvalidArgumentError("replay transition has a non-finite observation or action");
  }
  const int64_t slot = total_added_ % capacity_;
  EnsureSlot(slot);
  float* row = RowPtr(slot);
  std::memcpy(row, obs.data(), obs_dim_ * sizeof(float));
  std::memcpy(row + obs_dim_, action.data(), action_dim_ * sizeof(float));
  row[obs_dim_ + action_dim_] = reward;
  std::memcpy(row + obs_dim_ + action_dim_ + 1, next_obs.data(), obs_dim_ * sizeof(float));
  chunks_[slot >> kChunkRowsLog2].terminal[slot & (kChunkRows - 1)] = terminal ? 1 : 0;
  ++total_added_;
  return Status::Ok();
}

void ReplayBuffer::Sample(int64_t batch, Rng& rng, SacBatch* out) const {
  BTRL_CHECK_GT(size(), 0) << "sampling an empty replay buffer";
  if (!out->action.defined() || out->action.size(0) != batch) {
    out->obs_pair = at::empty({2 * batch, obs_dim_}, at::kFloat);
    out->action = at::empty({batch, action_dim_}, at::kFloat);
    out->reward = at::empty({batch}, at::kFloat);
    out->terminal = at::empty({batch}, at::kFloat);
  }
  float* obs = out->obs_pair.data_ptr<float>();
  float* next = obs + batch * obs_dim_;
  float* act = out->action.data_ptr<float>();
  float* rew = out->reward.data_ptr<float>();
  float* term = out->terminal.data_ptr<float>();
  const uint64_t n = static_cast<uint64_t>(size());
  for (int64_t b = 0; b < batch; ++b) {
    const int64_t slot = static_cast<int64_t>(rng.UniformInt(n));
    const float* row = RowPtr(slot);
    std::memcpy(obs + b * obs_dim_, row, obs_dim_ * sizeof(float));
    std::memcpy(act + b * action_dim_, row + obs_dim_, action_dim_ * sizeof(float));
    rew[b] = row[obs_dim_ + action_dim_];
    std::memcpy(next + b * obs_dim_, row + obs_dim_ + action_dim_ + 1, obs_dim_ * sizeof(float));
    term[b] = chunks_[slot >> kChunkRowsLog2].terminal[slot & (kChunkRows - 1)] ? 1.0f : 0.0f;
  }
}

int64_t ReplayBuffer::allocated_bytes() const {
  int64_t bytes = 0;
  for (const Chunk& c : chunks_) bytes += c.nrows * (floats_per_row() * 4 + 1);
  return bytes;
}

void ReplayBuffer::ReadRow(int64_t k, float* row_floats, bool* terminal) const {
  BTRL_CHECK(k >= 0 && k < total_added_ && k >= total_added_ - capacity_) << "row " << k;
  const int64_t slot = k % capacity_;
  std::memcpy(row_floats, RowPtr(slot), floats_per_row() * sizeof(float));
  *terminal = chunks_[slot >> kChunkRowsLog2].terminal[slot & (kChunkRows - 1)] != 0;
}

void ReplayBuffer::Clear() {
  chunks_.clear();
  total_added_ = 0;
}

void ReplayBuffer::WriteRow(int64_t k, const float* row_floats, bool terminal) {
  const int64_t slot = k % capacity_;
  EnsureSlot(slot);
  std::memcpy(RowPtr(slot), row_floats, floats_per_row() * sizeof(float));
  chunks_[slot >> kChunkRowsLog2].terminal[slot & (kChunkRows - 1)] = terminal ? 1 : 0;
}

}  // namespace btrl::rl
