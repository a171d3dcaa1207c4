// CRC-32C (Castagnoli), the checksum stored beside every checkpoint state and replay-log chunk
// (as LevelDB does for its blocks): it detects a torn or bit-rotten blob, not tampering.
// PERSISTED: the values live in checkpoints.state_crc32c and replay_log.data_crc32c; the
// polynomial and bit order (reflected 0x82F63B78, initial and final XOR 0xFFFFFFFF, as iSCSI and
// ext4 use it) must never change.
//
// Uses the SSE4.2 crc32 instruction when the CPU has it (several GB/s), else a table.
// Thread safety: pure functions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace btrl::storage {

// The CRC-32C of data, continuing from `crc` (the value of the preceding bytes; 0 to start).
uint32_t Crc32cExtend(uint32_t crc, const void* data, size_t n);

inline uint32_t Crc32c(std::string_view data) { return Crc32cExtend(0, data.data(), data.size()); }

// The table implementation, used when the CPU lacks SSE4.2 (exposed so tests cover it).
uint32_t Crc32cExtendPortable(uint32_t crc, const void* data, size_t n);

}  // namespace btrl::storage
