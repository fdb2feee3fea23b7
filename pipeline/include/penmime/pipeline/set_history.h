#pragma once
// The set's edit history (DESIGN §4; the history tables and their triggers
// in pipeline/sql/migration_4_history.sql). Every set-edit function records
// its change as one named step, in its own transaction; undo and redo replay
// a step's changed rows backwards, so an undone edit leaves every row as it
// was (same ids, same values, same BLOB bytes), in this process or a later
// one, whichever tool (the editor, `penmime set`) made it.

#include <optional>
#include <string>
#include <vector>

#include "penmime/pipeline/motion_set_db.h"

namespace penmime {

// The steps kept: older ones are forgotten as new ones are made.
inline constexpr int kHistorySteps = 200;

// The transaction of an edit, recorded as the history step `name`. Begun
// while another step records (an edit made of other edits, as the editor's
// are), it joins that step. The step is kept when it changed something; a new
// step discards the undone ones (there is no redo past a new edit). An edit
// that changed nothing is rolled back: the file stays as it was.
class HistoryTransaction {
 public:
  HistoryTransaction(MotionSetDb& set, const std::string& name);
  HistoryTransaction(const HistoryTransaction&) = delete;
  void commit();

 private:
  Database& db_;
  Transaction transaction_;
  std::optional<int64_t> step_;  // the step this transaction records, unless it joined one
};

struct HistoryStep {
  int64_t id = 0;  // never reused: names the state the step leads to
  std::string name;
  bool undone = false;
};

// Every step, oldest first.
std::vector<HistoryStep> history(MotionSetDb& set);
// The step undo would take back, and the one redo would make again.
std::optional<HistoryStep> undo_step(MotionSetDb& set);
std::optional<HistoryStep> redo_step(MotionSetDb& set);

struct ReplayedStep {
  HistoryStep step;
  std::vector<std::string> tables;  // the tables whose rows it changed
};

// Takes the last done step back, or makes the first undone one again, in one
// transaction; nullopt when there is none. Throws SetEditError, changing
// nothing, when the set no longer holds the rows the step changed.
std::optional<ReplayedStep> undo_edit(MotionSetDb& set);
std::optional<ReplayedStep> redo_edit(MotionSetDb& set);

}  // namespace penmime
