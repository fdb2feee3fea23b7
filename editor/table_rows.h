#pragma once
// The rows of a motion set's tables as typed values, and the difference
// between two states of the file. Undo and redo write such a difference back,
// so an undone edit leaves every row exactly as it was (same ids, same
// values, same BLOB bytes), whatever the pipeline function that made it.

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
// (the clip table's frame BLOBs when an edit cannot change them).
Snapshot read_snapshot(Database& db, const std::vector<std::string>& skip = {});

struct TableChange {
  std::string table;
  std::vector<std::string> columns;
  std::vector<int> key;
  std::vector<Row> removed, added;            // rows only in the older / newer state
  std::vector<std::pair<Row, Row>> modified;  // (older, newer) rows with the same key
};

// What turns `older` into `newer`, table by table in creation order.
struct Change {
  std::vector<TableChange> tables;
  bool empty() const { return tables.empty(); }
};

Change difference(const Snapshot& older, const Snapshot& newer);

// Writes `change` forward (older -> newer) or backward, in one transaction.
enum class Direction { forward, backward };
void write_change(Database& db, const Change& change, Direction direction);

}  // namespace penmime::editor
