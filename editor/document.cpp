#include "document.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "penmime/pipeline/file_write.h"
#include "table_rows.h"

namespace penmime::editor {
namespace {

std::string sql_text(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// The set's mesh, shared with the renderer that draws it.
std::shared_ptr<const SkinnedMesh> read_mesh(MotionSetDb& set) {
  std::optional<SkinnedMesh> mesh = set.mesh();
  return mesh ? std::make_shared<const SkinnedMesh>(std::move(*mesh)) : nullptr;
}

// A fresh, private copy of `path` to edit: VACUUM INTO gives a consistent
// snapshot even while another process has the set open. The copy is migrated
// to the current schema when it is opened; the original only when saved.
std::string working_copy_path(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() /
                       ("penmime-editor-" + std::to_string(getpid()) + "-" +
                        std::to_string(std::hash<std::string>{}(fs::absolute(path).string())));
  return (dir / fs::path(path).filename()).string();
}

std::string make_working_copy(const std::string& path) {
  const std::string working = working_copy_path(path);
  std::filesystem::create_directories(std::filesystem::path(working).parent_path());
  std::filesystem::remove(working);
  try {
    MotionSetDb::open(path, false);
  } catch (const DatabaseError&) {
    // An older schema, which a read-only open does not migrate: the copy will be.
  }
  Database original(path, Database::Mode::read_only);
  original.copy_to(working);
  return working;
}

// `path` opened for writing with an older schema's migration committed at
// once: MotionSetDb::open leaves it for the first edit, and the editor copies
// whole tables between the file and its working copy.
MotionSetDb open_migrated(const std::string& path) {
  MotionSetDb set = MotionSetDb::open(path, true);
  Transaction(set.db()).commit();
  return set;
}

SetContents read_contents(MotionSetDb& set) {
  SetContents c;
  c.clips = set.clips();
  c.examples = set.examples();
  for (const ClipRecord& clip : c.clips) c.contacts[clip.id] = set.contacts(clip.id);
  for (const ExampleRecord& e : c.examples) {
    c.keyframes[e.id] = set.keyframes(e.id);
    c.parameters[e.id] = set.parameters(e.id);
  }
  return c;
}

std::string value_text(const Value& v) {
  if (const auto* i = std::get_if<int64_t>(&v)) return std::to_string(*i);
  if (const auto* d = std::get_if<double>(&v)) {
    std::ostringstream s;
    s.precision(17);
    s << *d;
    return s.str();
  }
  if (const auto* t = std::get_if<std::string>(&v)) return sql_text(*t);
  if (const auto* b = std::get_if<std::vector<uint8_t>>(&v))
    return "blob[" + std::to_string(b->size()) + "]#" +
           std::to_string(std::hash<std::string_view>{}(
               std::string_view(reinterpret_cast<const char*>(b->data()), b->size())));
  return "NULL";
}

}  // namespace

Document::Document(const std::string& path) try
    : path_(path),
      working_path_(make_working_copy(path)),
      working_(open_migrated(working_path_)),
      contents_(read_contents(working_)),
      mesh_(read_mesh(working_)),
      undo_(undo_step(working_)),
      redo_(redo_step(working_)),
      saved_state_(state_id()) {
} catch (const std::exception& e) {
  // The copy is the editor's business: a refusal names the user's file, and
  // leaves no copy behind.
  const std::string working = working_copy_path(path);
  std::error_code ignored;
  std::filesystem::remove_all(std::filesystem::path(working).parent_path(), ignored);
  throw std::runtime_error(naming_output(e.what(), working, path));
}

Document::~Document() {
  namespace fs = std::filesystem;
  std::error_code ignored;
  fs::remove_all(fs::path(working_path_).parent_path(), ignored);
}

const Clip& Document::clip(int64_t clip_id) {
  auto it = clips_.find(clip_id);
  if (it == clips_.end()) it = clips_.emplace(clip_id, working_.load_clip(clip_id)).first;
  return it->second;
}

void Document::apply(const Edit& edit) {
  const int64_t before = state_id();
  {
    // The pipeline's edits inside join this step: the editor's edit is undone as one.
    HistoryTransaction step(working_, edit.name);
    edit.apply(working_);
    step.commit();
  }
  const std::optional<HistoryStep> now = undo_step(working_);
  if (!now || now->id == before) return;  // nothing changed: the history is as it was
  changed(edit.touches_clips);
}

void Document::undo() {
  replayed(undo_edit(working_));
}

void Document::redo() {
  replayed(redo_edit(working_));
}

void Document::replayed(const std::optional<ReplayedStep>& step) {
  if (!step) return;
  const auto touched = [&](const char* table) {
    return std::find(step->tables.begin(), step->tables.end(), table) != step->tables.end();
  };
  changed(touched("clip") || touched("mesh") || touched("joint"));
}

void Document::changed(bool clips) {
  if (clips) {
    clips_.clear();  // an undone import may give a clip id to another clip later
    mesh_ = read_mesh(working_);
  }
  contents_ = read_contents(working_);
  undo_ = undo_step(working_);
  redo_ = redo_step(working_);
  ++revision_;
}

void Document::save() {
  // The original receives the working copy's rows in one transaction: a crash
  // leaves it at the last save, never half-written.
  open_migrated(path_);  // an older original is migrated first, to hold every table
  Database original(path_, Database::Mode::read_write);
  original.exec("ATTACH DATABASE " + sql_text(working_path_) + " AS working");
  {
    const std::vector<std::string> tables = table_names(original);
    Transaction transaction(original);
    for (auto t = tables.rbegin(); t != tables.rend(); ++t)
      original.exec("DELETE FROM main.\"" + *t + "\"");
    for (const std::string& t : tables)
      original.exec("INSERT INTO main.\"" + t + "\" SELECT * FROM working.\"" + t + "\"");
    transaction.commit();
  }
  original.exec("DETACH DATABASE working");
  saved_state_ = state_id();
}

const Validation& Document::validation() {
  if (validated_revision_ != revision_) {
    validation_ = validate_set(working_);
    validated_revision_ = revision_;
  }
  return validation_;
}

std::string dump_tables(Database& db) {
  std::string out;
  // The history changes with every edit, undo and redo: what they change is the rest.
  for (const TableRows& t : read_snapshot(db, {"history", "history_change", "history_value"})) {
    out += "table " + t.table + "\n";
    for (const auto& [key, row] : t.rows) {
      for (const Value& v : row) out += value_text(v) + " ";
      out += "\n";
    }
  }
  return out;
}

}  // namespace penmime::editor
