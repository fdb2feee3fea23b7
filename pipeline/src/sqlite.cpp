#include "penmime/pipeline/sqlite.h"

#include <sqlite3.h>
#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace penmime {
namespace {

// What went wrong, in the user's terms: SQLite's own text ("NOT NULL
// constraint failed: clip.name", "no such column: frames") names tables and
// columns a user never sees.
std::string reason(sqlite3* db) {
  if (!db) return "out of memory";
  switch (sqlite3_errcode(db)) {
    case SQLITE_CONSTRAINT:
    case SQLITE_MISMATCH:
      return "a value breaks the set's rules (the set may be damaged)";
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB:
      return "not a penmime motion set, or a damaged one";
    case SQLITE_READONLY:
      return "the set is on a read-only location";
    case SQLITE_FULL:
      return "the disk is full";
    case SQLITE_ERROR:  // "no such table: clip": a statement of ours the file cannot run
      return "its tables are not those of a penmime set (it may be damaged)";
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      return "another program holds the set locked; try again when it is done";
    case SQLITE_IOERR:
      return "the disk could not be read or written";
    case SQLITE_CANTOPEN:
      return "the file cannot be opened";
    case SQLITE_PERM:
    case SQLITE_AUTH:
      return "permission denied";
    case SQLITE_NOMEM:
      return "out of memory";
    case SQLITE_TOOBIG:
      return "a value is too large";
    default:  // no text of SQLite's: it names tables and SQL a user never sees
      return "the database failed (SQLite result code " + std::to_string(sqlite3_errcode(db)) + ")";
  }
}

[[noreturn]] void fail(sqlite3* db, const std::string& path, const std::string& what) {
  throw DatabaseError(path + ": " + what + ": " + reason(db));
}

// `path` as an SQLite URI ("file:/a%20b.sqlite"): everything but unreserved
// characters and '/' percent-encoded, so '?' and '#' in a name stay a name.
std::string file_uri(const std::string& path) {
  std::string uri = "file:";
  for (const unsigned char c : path) {
    if (std::isalnum(c) || c == '/' || c == '-' || c == '_' || c == '.' || c == '~') {
      uri += char(c);
    } else {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%%%02X", c);
      uri += hex;
    }
  }
  return uri;
}

// A WAL database is read through its -shm file, which a reader must be able
// to create. On a read-only folder or mount it cannot, so a file without a
// -wal (every edit checkpoints it) is opened as immutable instead.
// A -wal that holds changes needs the -shm beside it: on a read-only folder
// without one, the set cannot be read, and reading it as immutable would
// show it without those changes. Throws DatabaseError saying so.
bool needs_immutable_open(const std::string& path) {
  const std::filesystem::path p(path);
  const std::filesystem::path folder = p.parent_path().empty() ? "." : p.parent_path();
  if (::access(folder.c_str(), W_OK) == 0) return false;
  std::error_code ec;
  const uintmax_t wal = std::filesystem::file_size(path + "-wal", ec);
  if (ec || wal == 0) return true;
  if (std::filesystem::exists(path + "-shm", ec)) return false;
  throw DatabaseError(path + ": its changes in " + path +
                      "-wal cannot be read in a read-only folder (SQLite must create " + path +
                      "-shm there); copy the set and its -wal file to a writable folder");
}

// How a read-only command reads a set so that it leaves the set's folder as
// it found it, side files included (names and bytes).
enum class Reading {
  // Nothing SQLite could apply is beside the file: a read-only folder or
  // mount, or no -wal while a -shm is there (left by a crash: a connection
  // that has the set open keeps a -wal), which SQLite would rewrite and, last
  // to close, delete.
  immutable,
  // Nothing beside the file: a reader that cannot write would leave the
  // -wal and -shm it makes behind (only a writing connection deletes them
  // when it closes last), so a writing connection that refuses writes.
  query_only,
  // A -wal, with changes to apply or not (a crash's, another database's):
  // read alone (EXCLUSIVE locking mode, which keeps its index in memory and
  // never opens a -shm) by a writing connection that refuses writes and does
  // not checkpoint when it closes, so the -wal stays as it is too.
  exclusive,
  // A -journal (a crashed writer's, which a writing connection would apply
  // to the file), a file that cannot be written, or another connection that
  // has the set open (the side files are its own): read alongside.
  shared,
};

Reading reading_of(const std::string& path) {
  if (needs_immutable_open(path)) return Reading::immutable;
  std::error_code ec;
  if (::access(path.c_str(), W_OK) != 0 || std::filesystem::exists(path + "-journal", ec))
    return Reading::shared;
  if (std::filesystem::exists(path + "-wal", ec)) return Reading::exclusive;
  return std::filesystem::exists(path + "-shm", ec) ? Reading::immutable : Reading::query_only;
}

}  // namespace

Statement::Statement(sqlite3* db, std::string_view sql, const std::string& path)
    : db_(db), path_(&path) {
  if (sqlite3_prepare_v2(db, sql.data(), static_cast<int>(sql.size()), &stmt_, nullptr) !=
      SQLITE_OK)
    // A table or column the schema has is missing: the statement is ours, the fault the file's.
    fail(db, path, "the set is damaged or no penmime set");
}

Statement::Statement(Statement&& other) noexcept
    : stmt_(other.stmt_), db_(other.db_), path_(other.path_) {
  other.stmt_ = nullptr;
}

Statement::~Statement() {
  sqlite3_finalize(stmt_);
}

Statement& Statement::bind(int index, int64_t value) {
  if (sqlite3_bind_int64(stmt_, index, value) != SQLITE_OK) fail(db_, *path_, "bind");
  return *this;
}
Statement& Statement::bind(int index, double value) {
  if (sqlite3_bind_double(stmt_, index, value) != SQLITE_OK) fail(db_, *path_, "bind");
  return *this;
}
Statement& Statement::bind(int index, std::string_view text) {
  if (sqlite3_bind_text(stmt_, index, text.data(), static_cast<int>(text.size()),
                        SQLITE_TRANSIENT) != SQLITE_OK)
    fail(db_, *path_, "bind");
  return *this;
}
Statement& Statement::bind_blob(int index, const void* data, size_t size) {
  if (sqlite3_bind_blob64(stmt_, index, data, size, SQLITE_TRANSIENT) != SQLITE_OK)
    fail(db_, *path_, "bind");
  return *this;
}
Statement& Statement::bind_null(int index) {
  if (sqlite3_bind_null(stmt_, index) != SQLITE_OK) fail(db_, *path_, "bind");
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  fail(db_, *path_, "query failed");
}

void Statement::run() {
  if (step()) fail(db_, *path_, "statement returned a row");
  reset();
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

int64_t Statement::integer(int column) const {
  return sqlite3_column_int64(stmt_, column);
}
double Statement::real(int column) const {
  return sqlite3_column_double(stmt_, column);
}
std::string Statement::text(int column) const {
  const auto* p = sqlite3_column_text(stmt_, column);
  return p ? std::string(reinterpret_cast<const char*>(p), sqlite3_column_bytes(stmt_, column))
           : "";
}
std::vector<uint8_t> Statement::blob(int column) const {
  const auto* p = static_cast<const uint8_t*>(sqlite3_column_blob(stmt_, column));
  return p ? std::vector<uint8_t>(p, p + sqlite3_column_bytes(stmt_, column))
           : std::vector<uint8_t>();
}
bool Statement::is_null(int column) const {
  return sqlite3_column_type(stmt_, column) == SQLITE_NULL;
}

Database::Database(const std::string& path, Mode mode) : path_(path) {
  int flags = mode == Mode::read_only    ? SQLITE_OPEN_READONLY
              : mode == Mode::read_write ? SQLITE_OPEN_READWRITE
                                         : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  const Reading reading = mode == Mode::read_only ? reading_of(path) : Reading::shared;
  std::string name = path;
  if (mode == Mode::read_only && reading == Reading::immutable) {
    name = file_uri(path) + "?immutable=1";
    flags |= SQLITE_OPEN_URI;
  } else if (mode == Mode::read_only && reading != Reading::shared) {
    flags = SQLITE_OPEN_READWRITE;
    query_only_ = true;
  }
  try {
    open(name, flags);
    if (reading == Reading::exclusive && !reads_alone()) {
      // Another connection has the set open: read alongside it.
      sqlite3_close(db_);
      db_ = nullptr;
      query_only_ = false;
      open(path, SQLITE_OPEN_READONLY);
    }
    if (mode != Mode::read_only) exec("PRAGMA journal_mode = WAL");
  } catch (...) {
    sqlite3_close(db_);  // a damaged file can fail the first statement
    throw;
  }
}

void Database::open(const std::string& name, int flags) {
  if (sqlite3_open_v2(name.c_str(), &db_, flags | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
    const std::string message = reason(db_);
    sqlite3_close(db_);
    db_ = nullptr;
    throw DatabaseError(path_ + ": cannot open: " + message);
  }
  sqlite3_busy_timeout(db_, 10000);  // an editor and a command may share the file
  exec("PRAGMA foreign_keys = ON");
  if (query_only_) exec("PRAGMA query_only = ON");
}

bool Database::reads_alone() {
  sqlite3_db_config(db_, SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 1, nullptr);
  exec("PRAGMA locking_mode = EXCLUSIVE");
  // The first read takes the lock; another connection's SHARED lock (every
  // connection to a WAL database holds one) refuses it at once.
  sqlite3_busy_timeout(db_, 0);
  const int rc = sqlite3_exec(db_, "SELECT count(*) FROM sqlite_master", nullptr, nullptr, nullptr);
  sqlite3_busy_timeout(db_, 10000);
  return rc != SQLITE_BUSY;  // any other failure is the file's, and reported by the next read
}

Database::~Database() {
  sqlite3_close(db_);
}

void Database::exec(std::string_view sql) {
  char* message = nullptr;
  const std::string s(sql);
  if (sqlite3_exec(db_, s.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    sqlite3_free(message);
    throw DatabaseError(path_ + ": " + reason(db_));
  }
}

Statement Database::prepare(std::string_view sql) {
  return Statement(db_, sql, path_);
}
int64_t Database::last_insert_id() const {
  return sqlite3_last_insert_rowid(db_);
}
int Database::changes() const {
  return sqlite3_changes(db_);
}
bool Database::in_transaction() const {
  return sqlite3_get_autocommit(db_) == 0;
}

void Database::copy_to(const std::string& path) {
  if (query_only_) exec("PRAGMA query_only = OFF");  // VACUUM INTO counts as a write
  try {
    prepare("VACUUM INTO ?").bind(1, std::string_view(path)).run();
  } catch (...) {
    if (query_only_) exec("PRAGMA query_only = ON");
    throw;
  }
  if (query_only_) exec("PRAGMA query_only = ON");
}

Transaction::Transaction(Database& db) : db_(db), inner_(db.transactions_ > 0) {
  if (!db_.in_transaction()) db_.exec("BEGIN IMMEDIATE");
  ++db_.transactions_;
}

Transaction::~Transaction() {
  --db_.transactions_;
  if (!done_ && db_.in_transaction()) {
    try {
      db_.exec("ROLLBACK");
    } catch (const DatabaseError&) {
      // The connection already rolled back (e.g. after SQLITE_FULL); nothing left to undo.
    }
  }
}

void Transaction::commit() {
  if (!inner_) db_.exec("COMMIT");
  done_ = true;
}

}  // namespace penmime
