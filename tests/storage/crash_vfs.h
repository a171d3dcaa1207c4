// CrashVfs: an SQLite VFS that wraps the default one and, once armed, kills the process with
// _exit(kCrashExitCode) in the middle of a write — after a chosen number of bytes has gone to the
// WAL or to the main database file, writing only part of the buffer that crosses the limit (a
// torn write). This is how the crash tests stop a writer at an exact point inside a transaction,
// as LevelDB's tests wrap the Env.
//
// It can also just count: the bytes written to the target, and how many bytes had gone to the WAL
// at each WAL sync after arming (with synchronous=FULL a commit ends with a WAL sync, so these
// positions mark where transactions end). kWalSync crashes at the first WAL sync carrying more
// than `limit` bytes: every frame of that commit written, none synced.
//
// Thread safety: process-global state; use from one thread of a forked child.
#pragma once

#include <cstdint>
#include <vector>

namespace btrl::storage::testing {

inline constexpr const char* kCrashVfsName = "btrl-crash";
inline constexpr int kCrashExitCode = 77;

enum class CrashTarget { kNone, kWal, kMainDb, kWalSync };

// Registers the VFS (idempotent). Use OpenOptions::vfs = kCrashVfsName.
void RegisterCrashVfs();

// From now on count the bytes written to `target`; crash when the count would pass `limit` bytes
// (-1: never crash, only count).
void ArmCrash(CrashTarget target, int64_t limit);
void Disarm();

// Bytes written to the armed target since ArmCrash.
int64_t BytesWrittenSinceArmed();
// WAL bytes written since ArmCrash at each WAL sync since, in order (at most 16).
std::vector<int64_t> WalBytesAtSyncs();

}  // namespace btrl::storage::testing
