#include "penmime/pipeline/set_working_copy.h"

#include <filesystem>

#include "penmime/pipeline/set_tables.h"

namespace penmime {
MotionSetDb make_working_copy(const std::string& original, const std::string& working) {
  std::filesystem::remove(working);
  try {
    MotionSetDb::open(original, false);
  } catch (const DatabaseError&) {
    // An older schema, which a read-only open does not migrate: the copy will be.
  }
  Database(original, Database::Mode::read_only).copy_to(working);
  // The migration MotionSetDb::open leaves for the first edit is committed at
  // once: a save copies whole tables between the set and its working copy.
  MotionSetDb set = MotionSetDb::open(working, true);
  Transaction(set.db()).commit();
  return set;
}

void save_working_copy(MotionSetDb& working, const std::string& original) {
  // An older set's migration stays open here, joined by the save's
  // transaction: the set is migrated and saved together, or not at all.
  MotionSetDb set = MotionSetDb::open(original, true);
  Database& db = set.db();
  {
    Transaction transaction(db);
    db.prepare("ATTACH DATABASE ? AS working").bind(1, working.path()).run();
    const std::vector<std::string> tables = table_names(db);
    for (auto t = tables.rbegin(); t != tables.rend(); ++t)
      db.exec("DELETE FROM main." + quoted_name(*t));
    for (const std::string& t : tables)
      db.exec("INSERT INTO main." + quoted_name(t) + " SELECT * FROM working." + quoted_name(t));
    transaction.commit();
  }
  db.exec("DETACH DATABASE working");
}

}  // namespace penmime
