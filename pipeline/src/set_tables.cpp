#include "penmime/pipeline/set_tables.h"

#include <algorithm>
#include <sstream>

#include "penmime/pipeline/asset.h"

namespace penmime {
namespace {

Row key_of(const Row& row, const std::vector<int>& key) {
  Row out;
  for (int c : key) out.push_back(row[c]);
  return out;
}

std::string quoted_text(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string value_text(const Value& v) {
  if (const auto* i = std::get_if<int64_t>(&v)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&v)) {
    std::ostringstream s;
    s.precision(17);
    s << *d;
    return s.str();
  }
  if (const auto* t = std::get_if<std::string>(&v)) return quoted_text(*t);
  if (const auto* b = std::get_if<std::vector<uint8_t>>(&v))
    return "blob[" + std::to_string(b->size()) + "]#" +
           std::to_string(content_hash(b->data(), b->size()));
  return "NULL";
}

// Goes on hashing from `h` with `size` bytes at `data`, preceded by their
// count, so that no two sequences of values hash alike by running together.
uint64_t hash_bytes(uint64_t h, const void* data, size_t size) {
  const uint64_t n = size;
  return content_hash(data, size, content_hash(&n, sizeof n, h));
}

uint64_t hash_value(uint64_t h, const Value& v) {
  const uint8_t type = static_cast<uint8_t>(v.index());
  h = content_hash(&type, 1, h);
  if (const auto* i = std::get_if<int64_t>(&v)) return content_hash(i, sizeof *i, h);
  if (const auto* d = std::get_if<double>(&v)) return content_hash(d, sizeof *d, h);
  if (const auto* t = std::get_if<std::string>(&v)) return hash_bytes(h, t->data(), t->size());
  if (const auto* b = std::get_if<std::vector<uint8_t>>(&v))
    return hash_bytes(h, b->data(), b->size());
  return h;
}

}  // namespace

Value column_value(const Statement& s, int column, const std::string& type) {
  if (type == "integer") return s.integer(column);
  if (type == "real") return s.real(column);
  if (type == "text") return s.text(column);
  if (type == "blob") return s.blob(column);
  return std::monostate{};
}

std::string quoted_name(const std::string& name) {
  return "\"" + name + "\"";
}

TableLayout table_layout(Database& db, const std::string& table) {
  TableLayout t;
  std::vector<std::pair<int64_t, int>> key;  // (position in the key, column)
  Statement s = db.prepare("SELECT name, pk FROM pragma_table_info(?) ORDER BY cid");
  s.bind(1, table);
  while (s.step()) {
    if (s.integer(1) > 0) key.emplace_back(s.integer(1), static_cast<int>(t.columns.size()));
    t.columns.push_back(s.text(0));
  }
  std::sort(key.begin(), key.end());
  for (const auto& [position, column] : key) t.key.push_back(column);
  return t;
}

std::vector<std::string> table_names(Database& db) {
  // sqlite_master lists tables in the order they were created.
  std::vector<std::string> out;
  Statement s = db.prepare(
      "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%' "
      "ORDER BY rowid");
  while (s.step()) out.push_back(s.text(0));
  return out;
}

Snapshot read_snapshot(Database& db, const std::vector<std::string>& skip) {
  Snapshot out;
  for (const std::string& table : table_names(db)) {
    if (std::find(skip.begin(), skip.end(), table) != skip.end()) continue;
    TableRows t{table, table_layout(db, table), {}};
    std::vector<int> key = t.layout.key;
    if (key.empty())
      for (size_t c = 0; c < t.layout.columns.size(); ++c) key.push_back(static_cast<int>(c));
    std::string select;
    for (const std::string& c : t.layout.columns)
      select +=
          (select.empty() ? "" : ", ") + ("typeof(" + quoted_name(c) + "), " + quoted_name(c));
    Statement s = db.prepare("SELECT " + select + " FROM " + quoted_name(table));
    const int n = static_cast<int>(t.layout.columns.size());
    while (s.step()) {
      Row row;
      for (int c = 0; c < n; ++c) row.push_back(column_value(s, 2 * c + 1, s.text(2 * c)));
      Row row_key = key_of(row, key);
      t.rows.emplace(std::move(row_key), std::move(row));
    }
    out.push_back(std::move(t));
  }
  return out;
}

std::string dump_tables(Database& db) {
  std::string out;
  for (const TableRows& t : read_snapshot(db, kHistoryTables)) {
    out += "table " + t.table + "\n";
    for (const auto& [key, row] : t.rows) {
      for (const Value& v : row) out += value_text(v) + " ";
      out += "\n";
    }
  }
  return out;
}

uint64_t tables_fingerprint(Database& db) {
  uint64_t h = kContentHashStart;
  for (const TableRows& t : read_snapshot(db)) {
    h = hash_bytes(h, t.table.data(), t.table.size());
    for (const std::string& c : t.layout.columns) h = hash_bytes(h, c.data(), c.size());
    const uint64_t rows = t.rows.size();
    h = content_hash(&rows, sizeof rows, h);
    // Rows alike in a table without a key come in an order the map leaves
    // open, but being alike, any order hashes the same.
    for (const auto& [key, row] : t.rows)
      for (const Value& v : row) h = hash_value(h, v);
  }
  return h;
}

}  // namespace penmime
