#include "services/common/checkpoint_chunks.h"

#include <algorithm>

namespace btrl::dds {

std::vector<std::pair<size_t, size_t>> ChunkRanges(size_t size, size_t chunk_bytes) {
  std::vector<std::pair<size_t, size_t>> out;
  const size_t n = std::max<size_t>(1, (size + chunk_bytes - 1) / chunk_bytes);
  for (size_t k = 0; k < n; ++k) out.push_back({k * chunk_bytes, std::min(size, (k + 1) * chunk_bytes)});
  return out;
}

bool ChunkAssembly::Add(uint32_t index, const ChunkMeta& meta, std::string_view data) {
  if (meta.num_chunks == 0 || index >= meta.num_chunks) return false;
  if (meta_.num_chunks == 0) {
    meta_ = meta;
    parts_.assign(meta.num_chunks, std::string());
    have_.assign(meta.num_chunks, false);
  } else if (!(meta == meta_)) {
    return false;
  }
  if (have_[index]) return true;
  parts_[index].assign(data);
  have_[index] = true;
  ++received_;
  return true;
}

bool ChunkAssembly::Take(std::string* learner_state, std::string* replay_rows) {
  if (!complete()) return false;
  std::string all;
  for (const std::string& p : parts_) all += p;
  const bool whole = all.size() >= meta_.state_bytes;
  if (whole) {
    *learner_state = all.substr(0, meta_.state_bytes);
    *replay_rows = all.substr(meta_.state_bytes);
  }
  *this = ChunkAssembly();
  return whole;
}

}  // namespace btrl::dds
