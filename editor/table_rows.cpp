#include "table_rows.h"

#include <algorithm>

namespace penmime::editor {

std::vector<std::string> table_names(Database& db) {
  // sqlite_master lists tables in the order they were created.
  std::vector<std::string> out;
  Statement s = db.prepare(
      "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%' "
      "ORDER BY rowid");
  while (s.step()) out.push_back(s.text(0));
  return out;
}

namespace {

std::string quoted(const std::string& name) {
  return "\"" + name + "\"";
}

TableRows table_layout(Database& db, const std::string& table) {
  TableRows t{table, {}, {}, {}};
  std::vector<std::pair<int64_t, int>> key;  // (position in the key, column)
  Statement s = db.prepare("SELECT name, pk FROM pragma_table_info(?) ORDER BY cid");
  s.bind(1, table);
  while (s.step()) {
    if (s.integer(1) > 0) key.emplace_back(s.integer(1), static_cast<int>(t.columns.size()));
    t.columns.push_back(s.text(0));
  }
  std::sort(key.begin(), key.end());
  for (const auto& [position, column] : key) t.key.push_back(column);
  if (t.key.empty())
    for (size_t c = 0; c < t.columns.size(); ++c) t.key.push_back(static_cast<int>(c));
  return t;
}

Value value_at(const Statement& s, int column, const std::string& type) {
  if (type == "integer") return s.integer(column);
  if (type == "real") return s.real(column);
  if (type == "text") return s.text(column);
  if (type == "blob") return s.blob(column);
  return std::monostate{};
}

Row key_of(const Row& row, const std::vector<int>& key) {
  Row out;
  for (int c : key) out.push_back(row[c]);
  return out;
}

}  // namespace

Snapshot read_snapshot(Database& db, const std::vector<std::string>& skip) {
  Snapshot out;
  for (const std::string& table : table_names(db)) {
    if (std::find(skip.begin(), skip.end(), table) != skip.end()) continue;
    TableRows t = table_layout(db, table);
    std::string select;
    for (const std::string& c : t.columns)
      select += (select.empty() ? "" : ", ") + ("typeof(" + quoted(c) + "), " + quoted(c));
    Statement s = db.prepare("SELECT " + select + " FROM " + quoted(table));
    const int n = static_cast<int>(t.columns.size());
    while (s.step()) {
      Row row;
      for (int c = 0; c < n; ++c) row.push_back(value_at(s, 2 * c + 1, s.text(2 * c)));
      Row key = key_of(row, t.key);
      t.rows.emplace(std::move(key), std::move(row));
    }
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace penmime::editor
