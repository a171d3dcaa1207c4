// Copies a live database into a new file with SQLite's online backup API, in one step: the copy
// is made inside one read transaction of the source, so in WAL mode it is a consistent snapshot
// and the writer is never blocked.
//
// Thread safety: uses `src` for the duration of the call.
#pragma once

#include <string>

#include "core/common/status.h"
#include "storage/internal/sqlite.h"

namespace btrl::storage::internal {

// Writes the main database of `src` into `to`, which must not exist (kAlreadyExists otherwise).
// On failure the partial file is removed.
Status BackupTo(Connection& src, const std::string& to);

// `base` if no file has that name, else base + ".2", ".3", ...: a name for a new backup file.
std::string UnusedFileName(const std::string& base);

}  // namespace btrl::storage::internal
