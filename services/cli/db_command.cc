// `btrl db check | backup | migrate`: maintenance of a results database file. check and backup
// open it read-only (safe while a run writes); migrate backs it up, then moves its schema forward.
#include <cstdio>
#include <filesystem>

#include "services/cli/commands.h"
#include "services/cli/flags.h"
#include "storage/db_maintenance.h"
#include "storage/schema.h"

namespace btrl::cli {
namespace {

constexpr const char* kActions = "check | backup | migrate";

int Check(const std::string& db) {
  auto r = storage::CheckDatabase(db);
  if (!r.ok()) return FailWith("db check", r.status());
  std::printf("database:       %s (%lld bytes, %lld pages of %lld bytes, %lld free)\n", db.c_str(),
              static_cast<long long>(r->file_bytes), static_cast<long long>(r->page_count),
              static_cast<long long>(r->page_size), static_cast<long long>(r->freelist_pages));
  std::printf("btrl database:  %s\n", r->is_btrl ? "yes" : "no");
  std::printf("schema version: %d (this btrl: %d)\n", r->schema_version, storage::kSchemaVersion);
  std::printf("journal mode:   %s\n", r->journal_mode.empty() ? "-" : r->journal_mode.c_str());
  std::printf("integrity:      %s\n", r->integrity_ok ? "ok" : "FAILED");
  std::string rows;
  for (const auto& [table, n] : r->table_rows) {
    if (!rows.empty()) rows += ", ";
    rows += table;
    rows += ' ';
    rows += std::to_string(n);
  }
  std::printf("rows:           %s\n", rows.empty() ? "-" : rows.c_str());
  std::printf("checkpoints:    %d verified\n", r->checkpoints_verified);
  std::printf("replay chunks:  %d verified\n", r->replay_chunks_verified);
  for (const std::string& p : r->problems) std::printf("problem:        %s\n", p.c_str());
  std::printf("status:         %s\n", r->ok() ? "ok" : "NOT OK");
  std::fflush(stdout);
  return r->ok() ? 0 : 1;
}

int Backup(const std::string& db, const std::string& to) {
  if (to.empty()) return Fail("db backup", "--to FILE is required", 2);
  if (Status s = storage::BackupDatabase(db, to); !s.ok()) return FailWith("db backup", s);
  std::error_code ec;
  std::printf("backed up %s to %s (%lld bytes)\n", db.c_str(), to.c_str(),
              static_cast<long long>(std::filesystem::file_size(to, ec)));
  return 0;
}

int Migrate(const std::string& db) {
  auto m = storage::MigrateDatabase(db);
  if (!m.ok()) return FailWith("db migrate", m.status());
  if (m->from_version == m->to_version) {
    std::printf("%s: schema version %d is current; nothing to migrate\n", db.c_str(), m->to_version);
  } else {
    std::printf("%s: migrated schema version %d -> %d (backup: %s)\n", db.c_str(), m->from_version,
                m->to_version, m->backup_path.empty() ? "none, the file was empty" : m->backup_path.c_str());
  }
  return 0;
}

}  // namespace

int DbCommand(const std::vector<std::string>& args) {
  std::string db = "btrl.db", to;
  Flags f("db", std::string("db <") + kActions + "> [flags]\n"
                 "  check    integrity check, schema version, row counts, checkpoint checksums "
                 "(exit 0 only if all is ok)\n"
                 "  backup   consistent copy with SQLite's online backup API (safe while a run writes)\n"
                 "  migrate  back up, then migrate the schema forward to this btrl's version");
  f.String("db", &db, "the results database");
  f.String("to", &to, "backup: the new file to write (must not exist)");
  if (auto exit_code = f.ParseCommandLine(args)) return *exit_code;
  if (f.positional().size() != 1) return Fail("db", std::string("say what to do: ") + kActions, 2);
  const std::string& action = f.positional()[0];
  if (action == "check") return Check(db);
  if (action == "backup") return Backup(db, to);
  if (action == "migrate") return Migrate(db);
  return Fail("db", "unknown action '" + action + "' (" + kActions + ")", 2);
}

}  // namespace btrl::cli
