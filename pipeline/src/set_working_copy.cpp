#include "penmime/pipeline/set_working_copy.h"

#include <filesystem>

#include "penmime/pipeline/file_write.h"
#include "penmime/pipeline/set_output.h"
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

uint64_t save_working_copy(MotionSetDb& working, const std::string& original, uint64_t state) {
  // An older set's migration stays open here, joined by the save's
  // transaction: the set is migrated and saved together, or not at all.
  MotionSetDb set = MotionSetDb::open(original, true);
  Database& db = set.db();
  uint64_t saved = 0;
  {
    // BEGIN IMMEDIATE: from the check to the commit no other writer comes between.
    Transaction transaction(db);
    if (tables_fingerprint(db) != state)
      throw SetChangedOnDisk(original +
                             " changed on disk since it was opened or last saved (another "
                             "program edited it): not saved");
    db.prepare("ATTACH DATABASE ? AS working").bind(1, working.path()).run();
    const std::vector<std::string> tables = table_names(db);
    for (auto t = tables.rbegin(); t != tables.rend(); ++t)
      db.exec("DELETE FROM main." + quoted_name(*t));
    for (const std::string& t : tables)
      db.exec("INSERT INTO main." + quoted_name(t) + " SELECT * FROM working." + quoted_name(t));
    saved = tables_fingerprint(db);
    transaction.commit();
  }
  db.exec("DETACH DATABASE working");
  return saved;
}

uint64_t save_working_copy_as(MotionSetDb& working, const std::string& output,
                              const std::vector<std::string>& inputs) {
  check_output_path(output, inputs);
  write_set_atomically(output, false, [&](const std::string& temp) { working.db().copy_to(temp); });
  return tables_fingerprint(working.db());
}

}  // namespace penmime
