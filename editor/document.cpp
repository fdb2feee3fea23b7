#include "document.h"

#include <unistd.h>

#include <filesystem>
#include <sstream>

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
std::string make_working_copy(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() /
                       ("penmime-editor-" + std::to_string(getpid()) + "-" +
                        std::to_string(std::hash<std::string>{}(fs::absolute(path).string())));
  fs::create_directories(dir);
  const std::string working = (dir / fs::path(path).filename()).string();
  fs::remove(working);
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

Document::Document(const std::string& path)
    : path_(path),
      working_path_(make_working_copy(path)),
      working_(open_migrated(working_path_)),
      contents_(read_contents(working_)),
      mesh_(read_mesh(working_)) {}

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
  // The clip and mesh tables hold every frame and vertex: read them only when the edit can change
  // them.
  const std::vector<std::string> skip =
      edit.touches_clips ? std::vector<std::string>{} : std::vector<std::string>{"clip", "mesh"};
  const Snapshot before = read_snapshot(working_.db(), skip);
  edit.apply(working_);
  Change change = difference(before, read_snapshot(working_.db(), skip));
  if (change.empty()) return;  // nothing to undo: keep the history as it was
  undo_.push_back({edit.name, std::move(change), edit.touches_clips, next_step_id_++});
  redo_.clear();
  changed(edit.touches_clips);
}

void Document::undo() {
  if (undo_.empty()) return;
  write_change(working_.db(), undo_.back().change, Direction::backward);
  redo_.push_back(std::move(undo_.back()));
  undo_.pop_back();
  changed(redo_.back().touches_clips);
}

void Document::redo() {
  if (redo_.empty()) return;
  write_change(working_.db(), redo_.back().change, Direction::forward);
  undo_.push_back(std::move(redo_.back()));
  redo_.pop_back();
  changed(undo_.back().touches_clips);
}

void Document::changed(bool clips) {
  if (clips) {
    clips_.clear();  // an undone import may give a clip id to another clip later
    mesh_ = read_mesh(working_);
  }
  contents_ = read_contents(working_);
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
  for (const TableRows& t : read_snapshot(db)) {
    out += "table " + t.table + "\n";
    for (const auto& [key, row] : t.rows) {
      for (const Value& v : row) out += value_text(v) + " ";
      out += "\n";
    }
  }
  return out;
}

}  // namespace penmime::editor
