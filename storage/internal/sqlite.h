// A thin RAII layer over the SQLite C API: a connection that caches its prepared statements, a
// statement with typed binds and column reads, an IMMEDIATE transaction that rolls back unless
// committed, and the mapping of SQLite result codes to Status. Nothing outside storage/ includes
// this header (btrl_storage links SQLite privately).
//
// Thread safety: a Connection and its statements belong to one thread at a time; the owners
// (ResultStore, ResultReader) serialize their calls with a mutex.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "core/common/status.h"

namespace btrl::storage::internal {

// A Status for SQLite result code `rc` (extended codes included). `what` says what was being done
// ("insert episode 12 of run 3"); the SQLite message of `db` (may be null) is appended.
// SQLITE_NOTADB and SQLITE_CORRUPT are kDataLoss, SQLITE_BUSY/LOCKED kUnavailable,
// SQLITE_CANTOPEN kNotFound, SQLITE_READONLY kFailedPrecondition, constraint violations
// kFailedPrecondition, anything else kInternal.
Status SqliteStatus(int rc, sqlite3* db, std::string_view what);

// A prepared statement. Either owned (finalized on destruction) or borrowed from a connection's
// cache (reset and its bindings cleared on destruction, so the next user starts clean and no read
// snapshot stays open). Binds take 1-based indexes, column reads 0-based ones, as SQLite does.
class Statement {
 public:
  Statement(sqlite3_stmt* stmt, bool owned) : stmt_(stmt), owned_(owned) {}
  Statement(Statement&& o) noexcept : stmt_(o.stmt_), owned_(o.owned_) { o.stmt_ = nullptr; }
  Statement& operator=(Statement&&) = delete;
  Statement(const Statement&) = delete;
  ~Statement();

  Statement& Bind(int i, int64_t v);
  Statement& Bind(int i, int v) { return Bind(i, static_cast<int64_t>(v)); }
  Statement& Bind(int i, double v);
  Statement& BindText(int i, std::string_view v);
  // The bytes must stay alive until the statement is reset (no copy is made).
  Statement& BindBlob(int i, std::string_view v);
  Statement& BindNull(int i);

  // Advances one row: true when a row is available, false when the statement is done.
  StatusOr<bool> Step();
  // Steps to completion (for statements that return no rows).
  Status Run();
  // Rewinds for another execution; the bindings are kept.
  void Reset() { sqlite3_reset(stmt_); }

  int ColumnCount() const;
  std::string ColumnName(int col) const;
  int ColumnType(int col) const;  // SQLITE_INTEGER, SQLITE_FLOAT, SQLITE_TEXT, SQLITE_BLOB, SQLITE_NULL
  bool IsNull(int col) const { return ColumnType(col) == SQLITE_NULL; }
  int64_t Int(int col) const;
  double Double(int col) const;
  std::string Text(int col) const;
  // Valid until the next Step or reset.
  std::string_view Blob(int col) const;

  sqlite3_stmt* get() const { return stmt_; }
  std::string Sql() const;

 private:
  sqlite3_stmt* stmt_;
  bool owned_;
};

class Connection {
 public:
  // flags: SQLITE_OPEN_READONLY or SQLITE_OPEN_READWRITE [| SQLITE_OPEN_CREATE]. `vfs` null: the
  // default VFS. SQLITE_OPEN_NOFOLLOW is not used; URIs are off, so `path` is a plain file name.
  static StatusOr<std::unique_ptr<Connection>> Open(const std::string& path, int flags,
                                                    const char* vfs = nullptr);
  ~Connection();  // finalizes the cached statements, then closes
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  sqlite3* get() const { return db_; }
  const std::string& path() const { return path_; }

  // Runs one or more statements that return no rows we need (DDL, PRAGMA assignments).
  Status Exec(std::string_view sql);
  // The statement for `sql`, prepared on first use and kept for the connection's lifetime.
  StatusOr<Statement> Cached(const std::string& sql);
  // A fresh statement for one-off SQL. *tail receives the unparsed rest when non-null.
  StatusOr<Statement> Prepare(std::string_view sql, std::string_view* tail = nullptr);

  // A single integer result (PRAGMA user_version, SELECT count(*) ...).
  StatusOr<int64_t> QueryInt(const std::string& sql);
  // A single text result.
  StatusOr<std::string> QueryText(const std::string& sql);

  int64_t LastInsertRowId() const { return sqlite3_last_insert_rowid(db_); }
  int Changes() const { return sqlite3_changes(db_); }

 private:
  Connection(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  sqlite3* db_;
  std::string path_;
  std::map<std::string, sqlite3_stmt*> cache_;
};

// Steps `st` to its end, calling row(st) -> Status for each row; stops at the first error.
template <typename Fn>
Status ForEachRow(Statement& st, Fn&& row) {
  while (true) {
    BTRL_ASSIGN_OR_RETURN(bool has, st.Step());
    if (!has) return Status::Ok();
    BTRL_RETURN_IF_ERROR(row(static_cast<const Statement&>(st)));
  }
}

// BEGIN IMMEDIATE ... COMMIT. IMMEDIATE takes the write lock up front (waiting up to the busy
// timeout), so a transaction never fails half-way because another writer got there first.
// Destroying an uncommitted transaction rolls it back.
class Transaction {
 public:
  static StatusOr<Transaction> Begin(Connection& conn);
  Transaction(Transaction&& o) noexcept : conn_(o.conn_) { o.conn_ = nullptr; }
  Transaction& operator=(Transaction&&) = delete;
  ~Transaction();
  Status Commit();

 private:
  explicit Transaction(Connection* conn) : conn_(conn) {}
  Connection* conn_;
};

}  // namespace btrl::storage::internal
