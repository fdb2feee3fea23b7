#pragma once
// A thin RAII layer over SQLite: a connection, prepared statements, and
// transactions that roll back unless committed. Errors throw DatabaseError
// with SQLite's message and the file name.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace penmime {

// What a database at a path is made of, as suffixes of that path: the file
// itself, then the side files SQLite keeps beside it (and makes even when
// only reading), which are part of it.
inline constexpr std::array<const char*, 4> kDatabaseFileSuffixes{"", "-wal", "-shm", "-journal"};
inline constexpr std::span<const char* const> kSideFileSuffixes =
    std::span<const char* const>(kDatabaseFileSuffixes).subspan(1);

class DatabaseError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Statement {
 public:
  Statement(sqlite3* db, std::string_view sql, const std::string& path);
  Statement(Statement&&) noexcept;
  Statement(const Statement&) = delete;
  ~Statement();

  // Binds parameters 1..n in order; returns *this for chaining.
  Statement& bind(int index, int64_t value);
  Statement& bind(int index, double value);
  Statement& bind(int index, std::string_view text);
  Statement& bind_blob(int index, const void* data, size_t size);
  Statement& bind_null(int index);

  bool step();  // true while a row is available
  void run();   // steps once, expecting no row
  void reset();

  int64_t integer(int column) const;
  double real(int column) const;
  std::string text(int column) const;
  std::vector<uint8_t> blob(int column) const;
  bool is_null(int column) const;

 private:
  sqlite3_stmt* stmt_ = nullptr;
  sqlite3* db_ = nullptr;
  const std::string* path_ = nullptr;
};

class Database {
 public:
  enum class Mode { read_only, read_write, create };
  Database(const std::string& path, Mode mode);
  Database(const Database&) = delete;
  ~Database();

  const std::string& path() const { return path_; }
  void exec(std::string_view sql);
  Statement prepare(std::string_view sql);
  int64_t last_insert_id() const;
  // Rows changed by the last statement.
  int changes() const;
  // A transaction is open (BEGIN without its COMMIT or ROLLBACK yet).
  bool in_transaction() const;
  // A consistent copy of the database in the new file `path` (VACUUM INTO),
  // from a read-only connection too: the copy is the only file written.
  void copy_to(const std::string& path);

 private:
  friend class Transaction;
  // Opens `name` (a path or URI) with SQLite's `flags`; throws DatabaseError.
  void open(const std::string& name, int flags);
  // Locks the set for this connection alone for as long as it is open, or
  // returns false when another connection has it open.
  bool reads_alone();
  sqlite3* db_ = nullptr;
  std::string path_;
  bool query_only_ = false;  // a read through a writing connection (see the constructor)
  int transactions_ = 0;     // Transaction objects alive on this connection
};

// BEGIN IMMEDIATE ... COMMIT; rolls back when destroyed uncommitted (an
// exception, a refused edit), so an edit is applied whole or not at all.
// Begun while a transaction is open (an older set's migration, which
// MotionSetDb::open leaves open), it joins that one: both commit together or
// roll back together. Begun inside another Transaction (an edit that calls
// other edits), its commit leaves the committing to the outer one.
class Transaction {
 public:
  explicit Transaction(Database& db);
  Transaction(const Transaction&) = delete;
  ~Transaction();
  void commit();
  // Inside another Transaction of the connection.
  bool nested() const { return inner_; }

 private:
  Database& db_;
  bool inner_ = false;  // inside another Transaction of the connection
  bool done_ = false;
};

}  // namespace penmime
