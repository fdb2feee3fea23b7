#include "penmime/pipeline/set_history.h"

#include <map>
#include <set>

#include "penmime/pipeline/set_edits.h"
#include "penmime/pipeline/set_integrity.h"
#include "penmime/pipeline/set_tables.h"

namespace penmime {
namespace {

// A changed row, as the history triggers wrote it down.
struct RowChange {
  std::string table, op;
  std::map<int64_t, Value> values;  // by column (history_value.col)
};

std::optional<int64_t> recording_step(Database& db) {
  Statement s = db.prepare("SELECT id FROM history WHERE state = 'recording'");
  return s.step() ? std::optional<int64_t>(s.integer(0)) : std::nullopt;
}

std::optional<HistoryStep> step_where(MotionSetDb& set, const char* where_order) {
  Statement s =
      set.db().prepare(std::string("SELECT id, name, state FROM history WHERE ") + where_order);
  if (!s.step()) return std::nullopt;
  return HistoryStep{s.integer(0), s.text(1), s.text(2) == "undone"};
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

// The step's changes in the order they were made.
std::vector<RowChange> changes_of(Database& db, int64_t step) {
  Statement s = db.prepare(
      "SELECT c.id, c.tbl, c.op, v.col, typeof(v.value), v.value FROM history_change c LEFT JOIN "
      "history_value v ON v.change_id = c.id WHERE c.step_id = ? ORDER BY c.id, v.col");
  s.bind(1, step);
  std::vector<RowChange> out;
  int64_t current = -1;
  while (s.step()) {
    if (s.integer(0) != current) {
      current = s.integer(0);
      out.push_back({s.text(1), s.text(2), {}});
    }
    if (!s.is_null(3)) out.back().values[s.integer(3)] = column_value(s, 5, s.text(4));
  }
  return out;
}

// The layout of a table the history records (one with history triggers):
// a history naming any other table is not one penmime wrote.
const TableLayout& layout_of(Database& db, const std::string& table,
                             std::map<std::string, TableLayout>& known) {
  if (const auto it = known.find(table); it != known.end()) return it->second;
  Statement tracked = db.prepare(
      "SELECT 1 FROM sqlite_master WHERE type = 'trigger' AND tbl_name = ? AND name = "
      "'history_' || ? || '_insert'");
  tracked.bind(1, table).bind(2, table);
  if (!tracked.step())
    throw DatabaseError(db.path() + ": the set is damaged: its history changes table '" + table +
                        "', which it does not record");
  return known[table] = table_layout(db, table);
}

const Value& value_of(const RowChange& c, int64_t column) {
  static const Value kNull;
  const auto it = c.values.find(column);
  return it == c.values.end() ? kNull : it->second;
}

std::string key_condition(const TableLayout& t) {
  std::string out;
  for (int c : t.key) out += (out.empty() ? "" : " AND ") + quoted_name(t.columns[c]) + " IS ?";
  return out;
}

// Changes `c`'s row back: deletes an inserted row, inserts a deleted one,
// and gives an updated one its former values.
void change_back(Database& db, const RowChange& c, const TableLayout& t) {
  const int n = int(t.columns.size());
  Statement s = [&] {
    if (c.op == "insert")
      return db.prepare("DELETE FROM " + quoted_name(c.table) + " WHERE " + key_condition(t));
    std::string names, marks, assignments;
    for (const std::string& column : t.columns) {
      names += (names.empty() ? "" : ", ") + quoted_name(column);
      marks += marks.empty() ? "?" : ", ?";
      assignments += (assignments.empty() ? "" : ", ") + quoted_name(column) + " = ?";
    }
    if (c.op == "delete")
      return db.prepare("INSERT INTO " + quoted_name(c.table) + " (" + names + ") VALUES (" +
                        marks + ")");
    return db.prepare("UPDATE " + quoted_name(c.table) + " SET " + assignments + " WHERE " +
                      key_condition(t));
  }();
  if (c.op == "insert") {
    for (size_t k = 0; k < t.key.size(); ++k) bind_value(s, int(k + 1), value_of(c, t.key[k]));
  } else {
    for (int column = 0; column < n; ++column) bind_value(s, column + 1, value_of(c, column));
    if (c.op == "update")
      for (size_t k = 0; k < t.key.size(); ++k)
        bind_value(s, n + int(k + 1), value_of(c, n + int64_t(k)));
  }
  s.run();
  if (db.changes() != 1)
    throw SetEditError("the set no longer holds the " + c.table +
                       " row its history changed: it was edited without recording");
}

// Replays `step` backwards; the triggers record the way back into it, so
// that replaying it again undoes the replay.
std::optional<ReplayedStep> replay(MotionSetDb& set, const std::optional<HistoryStep>& step) {
  if (!step) return std::nullopt;
  Database& db = set.db();
  Transaction transaction(db);
  if (recording_step(db)) throw SetEditError("an edit is under way: no undo or redo inside it");
  const std::vector<RowChange> changes = changes_of(db, step->id);
  db.prepare("DELETE FROM history_change WHERE step_id = ?").bind(1, step->id).run();
  db.prepare("UPDATE history SET state = 'recording' WHERE id = ?").bind(1, step->id).run();
  // Rows come back in the reverse order of their change, which may put a
  // child before its parent for a moment (joint.parent): checked at commit.
  db.exec("PRAGMA defer_foreign_keys = ON");
  std::map<std::string, TableLayout> layouts;
  std::set<std::string> tables;
  for (auto c = changes.rbegin(); c != changes.rend(); ++c) {
    change_back(db, *c, layout_of(db, c->table, layouts));
    tables.insert(c->table);
  }
  db.prepare("UPDATE history SET state = ? WHERE id = ?")
      .bind(1, step->undone ? "done" : "undone")
      .bind(2, step->id)
      .run();
  // The history is the file's too: the rows it brought back are checked as
  // an open checks the set's, before the replay is committed.
  try {
    check_set_integrity(set);
  } catch (const DatabaseError& e) {
    const std::string damaged = set.path() + ": the set is damaged: ";
    std::string what = e.what();
    if (what.starts_with(damaged)) what.erase(0, damaged.size());
    throw DatabaseError(damaged + "its history holds what the set may not: " + what);
  }
  transaction.commit();
  ReplayedStep out{*step, {tables.begin(), tables.end()}};
  out.step.undone = !step->undone;
  return out;
}

}  // namespace

HistoryTransaction::HistoryTransaction(MotionSetDb& set, const std::string& name)
    : db_(set.db()), transaction_(db_) {
  if (recording_step(db_)) return;
  db_.prepare("INSERT INTO history (name, state) VALUES (?, 'recording')").bind(1, name).run();
  step_ = db_.last_insert_id();
}

void HistoryTransaction::commit() {
  if (step_) {
    Statement changed = db_.prepare("SELECT 1 FROM history_change WHERE step_id = ?");
    changed.bind(1, *step_);
    if (!changed.step()) {
      // Nothing to undo. Alone, the transaction is rolled back when this is
      // destroyed: the file stays as it was, byte for byte, even an older
      // set's migration left for the first edit.
      if (!transaction_.nested()) return;
      db_.prepare("DELETE FROM history WHERE id = ?").bind(1, *step_).run();
    } else {
      db_.exec("DELETE FROM history WHERE state = 'undone'");
      db_.prepare("UPDATE history SET state = 'done' WHERE id = ?").bind(1, *step_).run();
      db_.prepare(
             "DELETE FROM history WHERE id NOT IN (SELECT id FROM history ORDER BY id DESC "
             "LIMIT ?)")
          .bind(1, int64_t(kHistorySteps))
          .run();
    }
  }
  transaction_.commit();
}

std::vector<HistoryStep> history(MotionSetDb& set) {
  std::vector<HistoryStep> out;
  Statement s = set.db().prepare(
      "SELECT id, name, state FROM history WHERE state != 'recording' ORDER BY id");
  while (s.step()) out.push_back({s.integer(0), s.text(1), s.text(2) == "undone"});
  return out;
}

std::optional<HistoryStep> undo_step(MotionSetDb& set) {
  return step_where(set, "state = 'done' ORDER BY id DESC LIMIT 1");
}

std::optional<HistoryStep> redo_step(MotionSetDb& set) {
  return step_where(set, "state = 'undone' ORDER BY id LIMIT 1");
}

std::optional<ReplayedStep> undo_edit(MotionSetDb& set) {
  return replay(set, undo_step(set));
}

std::optional<ReplayedStep> redo_edit(MotionSetDb& set) {
  return replay(set, redo_step(set));
}

}  // namespace penmime
