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

void bind_value(Statement& s, int index, const Value& v) {
  if (const auto* i = std::get_if<int64_t>(&v))
    s.bind(index, *i);
  else if (const auto* d = std::get_if<double>(&v))
    s.bind(index, *d);
  else if (const auto* t = std::get_if<std::string>(&v))
    s.bind(index, std::string_view(*t));
  else if (const auto* b = std::get_if<std::vector<uint8_t>>(&v))
    s.bind_blob(index, b->data(), b->size());
  else
    s.bind_null(index);
}

std::string key_condition(const TableChange& t) {
  std::string out;
  for (int c : t.key) out += (out.empty() ? "" : " AND ") + quoted(t.columns[c]) + " IS ?";
  return out;
}

void insert_rows(Database& db, const TableChange& t, const std::vector<Row>& rows) {
  if (rows.empty()) return;
  std::string names, marks;
  for (const std::string& c : t.columns) {
    names += (names.empty() ? "" : ", ") + quoted(c);
    marks += marks.empty() ? "?" : ", ?";
  }
  Statement s =
      db.prepare("INSERT INTO " + quoted(t.table) + " (" + names + ") VALUES (" + marks + ")");
  for (const Row& row : rows) {
    for (size_t c = 0; c < row.size(); ++c) bind_value(s, static_cast<int>(c + 1), row[c]);
    s.run();
    s.reset();
  }
}

void delete_rows(Database& db, const TableChange& t, const std::vector<Row>& rows) {
  if (rows.empty()) return;
  Statement s = db.prepare("DELETE FROM " + quoted(t.table) + " WHERE " + key_condition(t));
  // Last rows first: a row of a table that refers to itself (joint.parent)
  // only refers to rows with smaller keys, which must outlive it.
  for (auto row = rows.rbegin(); row != rows.rend(); ++row) {
    for (size_t k = 0; k < t.key.size(); ++k)
      bind_value(s, static_cast<int>(k + 1), (*row)[t.key[k]]);
    s.run();
    s.reset();
  }
}

void update_rows(Database& db, const TableChange& t, const std::vector<Row>& rows) {
  if (rows.empty()) return;
  std::string assignments;
  for (const std::string& c : t.columns)
    assignments += (assignments.empty() ? "" : ", ") + quoted(c) + " = ?";
  Statement s = db.prepare("UPDATE " + quoted(t.table) + " SET " + assignments + " WHERE " +
                           key_condition(t));
  const int n = static_cast<int>(t.columns.size());
  for (const Row& row : rows) {
    for (int c = 0; c < n; ++c) bind_value(s, c + 1, row[c]);
    for (size_t k = 0; k < t.key.size(); ++k)
      bind_value(s, n + static_cast<int>(k + 1), row[t.key[k]]);
    s.run();
    s.reset();
  }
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

Change difference(const Snapshot& older, const Snapshot& newer) {
  Change out;
  for (const TableRows& n : newer) {
    const auto o = std::find_if(older.begin(), older.end(),
                                [&](const TableRows& t) { return t.table == n.table; });
    static const std::map<Row, Row> kNone;
    const std::map<Row, Row>& old_rows = o == older.end() ? kNone : o->rows;
    TableChange t{n.table, n.columns, n.key, {}, {}, {}};
    for (const auto& [key, row] : old_rows) {
      const auto it = n.rows.find(key);
      if (it == n.rows.end())
        t.removed.push_back(row);
      else if (it->second != row)
        t.modified.emplace_back(row, it->second);
    }
    for (const auto& [key, row] : n.rows)
      if (!old_rows.contains(key)) t.added.push_back(row);
    if (!t.removed.empty() || !t.added.empty() || !t.modified.empty())
      out.tables.push_back(std::move(t));
  }
  return out;
}

void write_change(Database& db, const Change& change, Direction direction) {
  const bool forward = direction == Direction::forward;
  Transaction transaction(db);
  // Parents first for inserts; then updates, which may point at new parents;
  // deletes last and children first, so that no cascade reaches a row that stays.
  for (const TableChange& t : change.tables) {
    insert_rows(db, t, forward ? t.added : t.removed);
    std::vector<Row> updated;
    for (const auto& [older, newer] : t.modified) updated.push_back(forward ? newer : older);
    update_rows(db, t, updated);
  }
  for (auto t = change.tables.rbegin(); t != change.tables.rend(); ++t)
    delete_rows(db, *t, forward ? t->removed : t->added);
  transaction.commit();
}

}  // namespace penmime::editor
