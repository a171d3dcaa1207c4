#include "tests/storage/crash_vfs.h"

#include <sqlite3.h>
#include <unistd.h>

#include <cstring>

namespace btrl::storage::testing {
namespace {

struct State {
  CrashTarget target = CrashTarget::kNone;
  int64_t limit = -1;
  int64_t written = 0;
  int64_t wal_written = 0;  // since arming
  std::vector<int64_t> wal_syncs;
};
State g;

sqlite3_vfs g_vfs;
sqlite3_vfs* g_real = nullptr;
int g_header = 0;  // our part of each file, padded so the real file after it stays aligned

// Our file: the header SQLite sees, then the real file's storage.
struct File {
  sqlite3_file base;
  sqlite3_file* real;
  CrashTarget kind;
};

sqlite3_file* Real(sqlite3_file* f) { return reinterpret_cast<File*>(f)->real; }

int Close(sqlite3_file* f) {
  const int rc = Real(f)->pMethods->xClose(Real(f));
  return rc;
}
int Read(sqlite3_file* f, void* p, int n, sqlite3_int64 off) { return Real(f)->pMethods->xRead(Real(f), p, n, off); }
int Write(sqlite3_file* f, const void* p, int n, sqlite3_int64 off) {
  const CrashTarget kind = reinterpret_cast<File*>(f)->kind;
  if (g.target != CrashTarget::kNone) {
    if (kind == CrashTarget::kWal) g.wal_written += n;
    if (kind == g.target) {
      if (g.limit >= 0 && g.written + n > g.limit) {
        const int partial = static_cast<int>(g.limit - g.written);
        if (partial > 0) Real(f)->pMethods->xWrite(Real(f), p, partial, off);
        _exit(kCrashExitCode);
      }
      g.written += n;
    }
  }
  return Real(f)->pMethods->xWrite(Real(f), p, n, off);
}
int Truncate(sqlite3_file* f, sqlite3_int64 size) { return Real(f)->pMethods->xTruncate(Real(f), size); }
int Sync(sqlite3_file* f, int flags) {
  if (g.target != CrashTarget::kNone && reinterpret_cast<File*>(f)->kind == CrashTarget::kWal) {
    if (g.target == CrashTarget::kWalSync && g.wal_written > g.limit) _exit(kCrashExitCode);
    if (g.wal_syncs.size() < 16) g.wal_syncs.push_back(g.wal_written);
  }
  return Real(f)->pMethods->xSync(Real(f), flags);
}
int FileSize(sqlite3_file* f, sqlite3_int64* size) { return Real(f)->pMethods->xFileSize(Real(f), size); }
int Lock(sqlite3_file* f, int l) { return Real(f)->pMethods->xLock(Real(f), l); }
int Unlock(sqlite3_file* f, int l) { return Real(f)->pMethods->xUnlock(Real(f), l); }
int CheckReservedLock(sqlite3_file* f, int* out) { return Real(f)->pMethods->xCheckReservedLock(Real(f), out); }
int FileControl(sqlite3_file* f, int op, void* arg) { return Real(f)->pMethods->xFileControl(Real(f), op, arg); }
int SectorSize(sqlite3_file* f) { return Real(f)->pMethods->xSectorSize(Real(f)); }
int DeviceCharacteristics(sqlite3_file* f) { return Real(f)->pMethods->xDeviceCharacteristics(Real(f)); }
int ShmMap(sqlite3_file* f, int page, int size, int extend, void volatile** p) {
  return Real(f)->pMethods->xShmMap(Real(f), page, size, extend, p);
}
int ShmLock(sqlite3_file* f, int offset, int n, int flags) { return Real(f)->pMethods->xShmLock(Real(f), offset, n, flags); }
void ShmBarrier(sqlite3_file* f) { Real(f)->pMethods->xShmBarrier(Real(f)); }
int ShmUnmap(sqlite3_file* f, int del) { return Real(f)->pMethods->xShmUnmap(Real(f), del); }
int Fetch(sqlite3_file* f, sqlite3_int64 off, int n, void** p) { return Real(f)->pMethods->xFetch(Real(f), off, n, p); }
int Unfetch(sqlite3_file* f, sqlite3_int64 off, void* p) { return Real(f)->pMethods->xUnfetch(Real(f), off, p); }

// Two method tables: a real file may be version 1 (no shared memory) or 3.
sqlite3_io_methods MakeMethods(int version) {
  sqlite3_io_methods m{};
  m.iVersion = version;
  m.xClose = Close;
  m.xRead = Read;
  m.xWrite = Write;
  m.xTruncate = Truncate;
  m.xSync = Sync;
  m.xFileSize = FileSize;
  m.xLock = Lock;
  m.xUnlock = Unlock;
  m.xCheckReservedLock = CheckReservedLock;
  m.xFileControl = FileControl;
  m.xSectorSize = SectorSize;
  m.xDeviceCharacteristics = DeviceCharacteristics;
  if (version >= 2) {
    m.xShmMap = ShmMap;
    m.xShmLock = ShmLock;
    m.xShmBarrier = ShmBarrier;
    m.xShmUnmap = ShmUnmap;
  }
  if (version >= 3) {
    m.xFetch = Fetch;
    m.xUnfetch = Unfetch;
  }
  return m;
}
sqlite3_io_methods g_methods[4] = {MakeMethods(1), MakeMethods(1), MakeMethods(2), MakeMethods(3)};

int Open(sqlite3_vfs*, const char* name, sqlite3_file* f, int flags, int* out_flags) {
  File* file = reinterpret_cast<File*>(f);
  file->real = reinterpret_cast<sqlite3_file*>(reinterpret_cast<char*>(file) + g_header);
  file->kind = (flags & SQLITE_OPEN_WAL) ? CrashTarget::kWal
               : (flags & SQLITE_OPEN_MAIN_DB) ? CrashTarget::kMainDb
                                               : CrashTarget::kNone;
  file->base.pMethods = nullptr;
  const int rc = g_real->xOpen(g_real, name, file->real, flags, out_flags);
  if (rc == SQLITE_OK && file->real->pMethods != nullptr) {
    file->base.pMethods = &g_methods[file->real->pMethods->iVersion > 3 ? 3 : file->real->pMethods->iVersion];
  }
  return rc;
}

}  // namespace

void RegisterCrashVfs() {
  if (g_real != nullptr) return;
  g_real = sqlite3_vfs_find(nullptr);
  g_vfs = *g_real;
  g_vfs.zName = kCrashVfsName;
  g_header = static_cast<int>((sizeof(File) + 15) / 16 * 16);
  g_vfs.szOsFile = g_header + g_real->szOsFile;
  g_vfs.xOpen = Open;
  g_vfs.pAppData = nullptr;
  sqlite3_vfs_register(&g_vfs, /*makeDflt=*/0);
}

void ArmCrash(CrashTarget target, int64_t limit) {
  g = State{};
  g.target = target;
  g.limit = limit;
}

void Disarm() { g.target = CrashTarget::kNone; }
int64_t BytesWrittenSinceArmed() { return g.written; }
std::vector<int64_t> WalBytesAtSyncs() { return g.wal_syncs; }

}  // namespace btrl::storage::testing
