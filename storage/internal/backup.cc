#include "storage/internal/backup.h"

#include <filesystem>
#include <system_error>

namespace btrl::storage::internal {

Status BackupTo(Connection& src, const std::string& to) {
  std::error_code ec;
  if (std::filesystem::exists(to, ec)) return AlreadyExistsError(to + " already exists");
  auto dest = Connection::Open(to, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  if (!dest.ok()) return dest.status();
  auto remove_partial = [&] {
    dest->reset();
    std::filesystem::remove(to, ec);
  };
  sqlite3_backup* b = sqlite3_backup_init((*dest)->get(), "main", src.get(), "main");
  if (b == nullptr) {
    Status s = SqliteStatus(sqlite3_errcode((*dest)->get()), (*dest)->get(), "backup to " + to);
    remove_partial();
    return s;
  }
  // -1: every page in one step, i.e. one read transaction on the source (a consistent snapshot;
  // a step-by-step copy would restart whenever another connection writes in between).
  // BUSY only happens while a rollback-journal writer holds its lock: retry for up to 10 s.
  int rc = sqlite3_backup_step(b, -1);
  for (int tries = 0; (rc == SQLITE_BUSY || rc == SQLITE_LOCKED) && tries < 1000; ++tries) {
    sqlite3_sleep(10);
    rc = sqlite3_backup_step(b, -1);
  }
  const int finish = sqlite3_backup_finish(b);
  if (rc != SQLITE_DONE || finish != SQLITE_OK) {
    Status s = SqliteStatus(rc != SQLITE_DONE ? rc : finish, (*dest)->get(), "backup to " + to);
    remove_partial();
    return s;
  }
  return Status::Ok();
}

std::string UnusedFileName(const std::string& base) {
  std::error_code ec;
  if (!std::filesystem::exists(base, ec)) return base;
  for (int i = 2;; ++i) {
    std::string name = base + "." + std::to_string(i);
    if (!std::filesystem::exists(name, ec)) return name;
  }
}

}  // namespace btrl::storage::internal
