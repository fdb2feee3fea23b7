#pragma once
// The rows of a motion set's tables as typed values, read the same way for
// every table: the history replays them (set_history.h), the editor saves
// and compares whole sets with them (set_working_copy.h), tests diff them.

#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "penmime/pipeline/sqlite.h"

namespace penmime {

// One SQLite value: NULL, INTEGER, REAL, TEXT or BLOB.
using Value = std::variant<std::monostate, int64_t, double, std::string, std::vector<uint8_t>>;
using Row = std::vector<Value>;

// The value in `column` of the statement's row, whose SQLite type
// ("integer", "real", "text", "blob" or "null", as typeof() names it) is `type`.
Value column_value(const Statement& s, int column, const std::string& type);

// A table name or column name as an SQL identifier.
std::string quoted_name(const std::string& name);

// A table's columns in order, and its primary key as positions among them
// (empty when the table has none).
struct TableLayout {
  std::vector<std::string> columns;
  std::vector<int> key;
};
TableLayout table_layout(Database& db, const std::string& table);

struct TableRows {
  std::string table;
  TableLayout layout;
  // By primary key (by the whole row in a table without one; rows alike are each kept).
  std::multimap<Row, Row> rows;
};

// Tables listed in creation order, so parents come before the tables that
// reference them.
using Snapshot = std::vector<TableRows>;

// The set's tables in creation order.
std::vector<std::string> table_names(Database& db);

// All rows of every table, in creation order; `skip` tables are left out
// (the history tables, which every edit changes).
Snapshot read_snapshot(Database& db, const std::vector<std::string>& skip = {});

// The history's tables, which every edit, undo and redo changes.
inline const std::vector<std::string> kHistoryTables{"history", "history_change", "history_value"};

// The content of every table of `db` but the history's, as text lines, for
// tests and diffs.
std::string dump_tables(Database& db);

// A hash of every row of every table, the history's included: two sets with
// the same rows have the same one, however SQLite stores them.
uint64_t tables_fingerprint(Database& db);

}  // namespace penmime
