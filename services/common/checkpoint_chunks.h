// Checkpoint chunks: a learner's checkpoint (serialised LearnerState followed by replay rows), cut
// into pieces small enough for one DDS sample and put back together by the scheduler, whatever
// order or how many times the pieces arrive. Pure code: the DDS message (CheckpointChunk in
// idl/dds/btrl.idl) is filled and read by the services.
//
// Thread safety: ChunkAssembly is not synchronised; one thread owns it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace btrl::dds {

// The [begin, end) byte ranges of a `size`-byte checkpoint in pieces of at most chunk_bytes; at
// least one range (an empty checkpoint is one empty piece). chunk_bytes > 0.
std::vector<std::pair<size_t, size_t>> ChunkRanges(size_t size, size_t chunk_bytes);

// What every piece of one checkpoint carries besides its bytes.
struct ChunkMeta {
  uint32_t num_chunks = 0;
  uint64_t state_bytes = 0;  // the LearnerState's length; the rest is replay rows
  int64_t replay_first_row = 0, replay_total_rows = 0;
  bool operator==(const ChunkMeta&) const = default;
};

class ChunkAssembly {
 public:
  // Adds piece `index`. A repeated piece is ignored; a piece whose meta contradicts the first
  // piece's, or an index out of range, is refused (false) and changes nothing.
  bool Add(uint32_t index, const ChunkMeta& meta, std::string_view data);
  bool complete() const { return meta_.num_chunks > 0 && received_ == meta_.num_chunks; }
  const ChunkMeta& meta() const { return meta_; }

  // Only when complete: the LearnerState bytes and the replay rows; the assembly is emptied.
  // False if the pieces are shorter than state_bytes says (a broken learner).
  bool Take(std::string* learner_state, std::string* replay_rows);

 private:
  ChunkMeta meta_;
  std::vector<std::string> parts_;
  std::vector<bool> have_;
  uint32_t received_ = 0;
};

}  // namespace btrl::dds
