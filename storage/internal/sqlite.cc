#include "storage/internal/sqlite.h"

#include <utility>

namespace btrl::storage::internal {

Status SqliteStatus(int rc, sqlite3* db, std::string_view what) {
  std::string msg(what);
  const char* detail = db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  if (detail != nullptr && *detail != '\0') msg += std::string(": ") + detail;
  switch (rc & 0xff) {
    case SQLITE_NOTADB:
    case SQLITE_CORRUPT:
      return DataLossError(msg);
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      return UnavailableError(msg);
    case SQLITE_CANTOPEN:
      return NotFoundError(msg);
    case SQLITE_READONLY:
    case SQLITE_CONSTRAINT:
      return FailedPreconditionError(msg);
    default:
      return InternalError(msg);
  }
}

Statement::~Statement() {
  if (stmt_ == nullptr) return;
  if (owned_) {
    sqlite3_finalize(stmt_);
  } else {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
}

// Bind errors (a wrong index, SQLITE_TOOBIG) surface as the error of the next Step, which SQLite
// reports through the statement, so the binders stay chainable.
Statement& Statement::Bind(int i, int64_t v) {
  sqlite3_bind_int64(stmt_, i, v);
  return *this;
}
Statement& Statement::Bind(int i, double v) {
  sqlite3_bind_double(stmt_, i, v);
  return *this;
}
Statement& Statement::BindText(int i, std::string_view v) {
  sqlite3_bind_text64(stmt_, i, v.data(), v.size(), SQLITE_TRANSIENT, SQLITE_UTF8);
  return *this;
}
Statement& Statement::BindBlob(int i, std::string_view v) {
  // A zero-length blob must still be a blob, not NULL: SQLite treats a null pointer as NULL.
  static const char kEmpty = 0;
  sqlite3_bind_blob64(stmt_, i, v.empty() ? &kEmpty : v.data(), v.size(), SQLITE_STATIC);
  return *this;
}
Statement& Statement::BindNull(int i) {
  sqlite3_bind_null(stmt_, i);
  return *this;
}

StatusOr<bool> Statement::Step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  // The start of the SQL is enough to tell which statement failed.
  std::string sql = Sql();
  if (sql.size() > 72) sql = sql.substr(0, 69) + "...";
  return SqliteStatus(rc, sqlite3_db_handle(stmt_), sql);
}

Status Statement::Run() {
  while (true) {
    BTRL_ASSIGN_OR_RETURN(bool row, Step());
    if (!row) return Status::Ok();
  }
}

int Statement::ColumnCount() const { return sqlite3_column_count(stmt_); }
std::string Statement::ColumnName(int col) const {
  const char* n = sqlite3_column_name(stmt_, col);
  return n != nullptr ? n : "";
}
int Statement::ColumnType(int col) const { return sqlite3_column_type(stmt_, col); }
int64_t Statement::Int(int col) const { return sqlite3_column_int64(stmt_, col); }
double Statement::Double(int col) const { return sqlite3_column_double(stmt_, col); }
std::string Statement::Text(int col) const {
  const unsigned char* t = sqlite3_column_text(stmt_, col);
  return t != nullptr ? std::string(reinterpret_cast<const char*>(t), sqlite3_column_bytes(stmt_, col))
                      : std::string();
}
std::string_view Statement::Blob(int col) const {
  const void* p = sqlite3_column_blob(stmt_, col);
  const int n = sqlite3_column_bytes(stmt_, col);
  return p != nullptr ? std::string_view(static_cast<const char*>(p), n) : std::string_view();
}
std::string Statement::Sql() const {
  const char* s = sqlite3_sql(stmt_);
  return s != nullptr ? s : "";
}

StatusOr<std::unique_ptr<Connection>> Connection::Open(const std::string& path, int flags,
                                                       const char* vfs) {
  sqlite3* db = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &db, flags | SQLITE_OPEN_FULLMUTEX, vfs);
  if (rc != SQLITE_OK) {
    Status s = SqliteStatus(rc, db, "cannot open " + path);
    sqlite3_close_v2(db);
    return s;
  }
  sqlite3_extended_result_codes(db, 1);
  return std::unique_ptr<Connection>(new Connection(db, path));
}

Connection::~Connection() {
  for (auto& [sql, stmt] : cache_) sqlite3_finalize(stmt);
  sqlite3_close_v2(db_);
}

Status Connection::Exec(std::string_view sql) {
  char* err = nullptr;
  const std::string text(sql);
  const int rc = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &err);
  if (rc == SQLITE_OK) return Status::Ok();
  std::string what = err != nullptr ? err : sqlite3_errstr(rc);
  sqlite3_free(err);
  // Keep the first line of the SQL: enough to say which statement failed.
  const std::string head = text.substr(0, text.find('\n'));
  return SqliteStatus(rc, nullptr, head + ": " + what);
}

StatusOr<Statement> Connection::Cached(const std::string& sql) {
  auto it = cache_.find(sql);
  if (it == cache_.end()) {
    sqlite3_stmt* stmt = nullptr;
    const int rc = sqlite3_prepare_v3(db_, sql.c_str(), static_cast<int>(sql.size()),
                                      SQLITE_PREPARE_PERSISTENT, &stmt, nullptr);
    if (rc != SQLITE_OK) return SqliteStatus(rc, db_, "prepare " + sql);
    it = cache_.emplace(sql, stmt).first;
  }
  return Statement(it->second, /*owned=*/false);
}

StatusOr<Statement> Connection::Prepare(std::string_view sql, std::string_view* tail) {
  sqlite3_stmt* stmt = nullptr;
  const char* rest = nullptr;
  const int rc = sqlite3_prepare_v2(db_, sql.data(), static_cast<int>(sql.size()), &stmt, &rest);
  if (rc != SQLITE_OK) return SqliteStatus(rc, db_, "prepare");
  if (stmt == nullptr) return InvalidArgumentError("no SQL statement (only blanks or comments)");
  if (tail != nullptr) *tail = sql.substr(rest != nullptr ? rest - sql.data() : sql.size());
  return Statement(stmt, /*owned=*/true);
}

StatusOr<int64_t> Connection::QueryInt(const std::string& sql) {
  BTRL_ASSIGN_OR_RETURN(Statement st, Prepare(sql));
  BTRL_ASSIGN_OR_RETURN(bool row, st.Step());
  if (!row) return InternalError(sql + ": returned no row");
  return st.Int(0);
}

StatusOr<std::string> Connection::QueryText(const std::string& sql) {
  BTRL_ASSIGN_OR_RETURN(Statement st, Prepare(sql));
  BTRL_ASSIGN_OR_RETURN(bool row, st.Step());
  if (!row) return InternalError(sql + ": returned no row");
  return st.Text(0);
}

StatusOr<Transaction> Transaction::Begin(Connection& conn) {
  BTRL_RETURN_IF_ERROR(conn.Exec("BEGIN IMMEDIATE"));
  return Transaction(&conn);
}

Transaction::~Transaction() {
  if (conn_ != nullptr) (void)conn_->Exec("ROLLBACK");
}

Status Transaction::Commit() {
  BTRL_CHECK(conn_ != nullptr) << "Commit() of a finished transaction";
  Status s = conn_->Exec("COMMIT");
  if (s.ok()) conn_ = nullptr;  // on failure the destructor rolls back
  return s;
}

}  // namespace btrl::storage::internal
