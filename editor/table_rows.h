#pragma once
// The rows of a motion set's tables as typed values, for tests to compare
// two states of a set row for row.

#include <map>
#include <string>
#include <variant>
#include <vector>

#include "penmime/pipeline/sqlite.h"

namespace penmime::editor {

// One SQLite value: NULL, INTEGER, REAL, TEXT or BLOB.
using Value = std::variant<std::monostate, int64_t, double, std::string, std::vector<uint8_t>>;
using Row = std::vector<Value>;

struct TableRows {
  std::string table;
  std::vector<std::string> columns;
  std::vector<int> key;     // primary-key columns (all columns when the table has none)
  std::map<Row, Row> rows;  // by key
};

// Tables listed in creation order, so parents come before the tables that
// reference them.
using Snapshot = std::vector<TableRows>;

// The set's tables in creation order.
std::vector<std::string> table_names(Database& db);

// All rows of every table, in creation order; `skip` tables are left out
// (the history tables, which every edit changes).
Snapshot read_snapshot(Database& db, const std::vector<std::string>& skip = {});

}  // namespace penmime::editor
