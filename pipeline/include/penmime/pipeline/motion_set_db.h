#pragma once
// The motion-set database (DESIGN §4; schema in pipeline/sql/schema.sql):
// typed reads and writes of clips, examples, keyframes, parameters, contacts
// and config. Callers group writes in a Transaction so that every edit is
// applied whole or not at all.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "penmime/clip.h"
#include "penmime/motion_set.h"
#include "penmime/pipeline/clip_annotations.h"
#include "penmime/pipeline/skinned_mesh.h"
#include "penmime/pipeline/sqlite.h"

namespace penmime {

// 2: the skinned mesh; 3: borrowed clips; 4: the edit history
inline constexpr int kSchemaVersion = 4;

struct ClipRecord {
  int64_t id = 0;
  std::string name, source_path, content_hash;
  double frame_time = 0;
  int frame_count = 0;
};

struct ExampleRecord {
  int64_t id = 0;
  std::string name;
  ModuleKind module = ModuleKind::locomotion;
  int64_t clip_id = 0;
  int first_frame = 0, last_frame = 0;  // inclusive
};

struct ParameterRecord {
  Parameter name = Parameter::speed;
  double value = 0;
  bool manual = false;
};

class MotionSetDb {
 public:
  // Creates a new, empty set; refuses to overwrite an existing file.
  static MotionSetDb create(const std::string& path, const std::string& name);
  // Opens an existing set: refuses files of a newer schema, migrates older
  // ones forward when writable, in a transaction the first edit's commits.
  static MotionSetDb open(const std::string& path, bool writable);

  Database& db() { return *db_; }
  const std::string& path() const { return db_->path(); }
  std::string name();

  // The set's skeleton; no joints before the first clip.
  Skeleton skeleton();
  // Why `s` cannot join this set ("joint 3: 'Spine' here, 'Spine1' in the set"), or "".
  std::string skeleton_mismatch(const Skeleton& s);

  std::optional<ClipRecord> find_clip(const std::string& content_hash, const std::string& name);
  std::optional<ClipRecord> find_clip(const std::string& name_or_id);
  // Inserts the clip (and, for the first clip, the skeleton). `world_frame_json`
  // records what normalisation did.
  int64_t insert_clip(const Clip& clip, const std::string& source_path,
                      const std::string& content_hash, const std::string& world_frame_json);
  std::vector<ClipRecord> clips();
  Clip load_clip(int64_t clip_id);

  // The module's id, inserting the module when the set has none of that kind.
  int64_t module_id(ModuleKind kind);
  std::vector<ModuleKind> modules();
  int64_t insert_example(const std::string& name, ModuleKind module, int64_t clip_id,
                         int first_frame, int last_frame);
  std::vector<ExampleRecord> examples();
  std::optional<ExampleRecord> find_example(const std::string& name);
  // Writes the module, clip and range of the example `e.id`.
  void update_example(const ExampleRecord& e);
  // Deletes the example with its keyframes and parameters.
  void delete_example(int64_t example_id);

  std::vector<ClipKeyframe> keyframes(int64_t example_id);
  void replace_keyframes(int64_t example_id, const std::vector<ClipKeyframe>& keyframes);

  std::vector<ParameterRecord> parameters(int64_t example_id);
  // A computed value never replaces a manual one.
  void set_parameter(int64_t example_id, Parameter name, double value, bool manual);
  void delete_parameter(int64_t example_id, Parameter name);

  std::vector<FootContact> contacts(int64_t clip_id);
  void replace_contacts(int64_t clip_id, const std::vector<FootContact>& contacts);

  // The figure's skinned mesh, if the set has one (schema version 2).
  std::optional<SkinnedMesh> mesh();
  // Stores the set's mesh (from `source_path`); throws DatabaseError when the
  // set has one already or the mesh does not fit the set's skeleton.
  void insert_mesh(const SkinnedMesh& mesh, const std::string& source_path,
                   const std::string& content_hash);
  // The content hash of the mesh's source file, or "" without a mesh.
  std::string mesh_source_hash();

  InterfaceConfig config();
  // False when `key` is no InterfaceConfig field.
  bool set_config(const std::string& key, double value);

 private:
  explicit MotionSetDb(std::unique_ptr<Database> db) : db_(std::move(db)) {}
  void check_schema(bool writable);
  std::unique_ptr<Database> db_;
};

// Throws DatabaseError saying so when the set at `path` (existing or to be
// made) or its folder is read-only: a read-only mount, or permissions.
void check_writable_location(const std::string& path);

// Why `s` differs from `reference` ("joint 3 is 'Spine1', the set's is 'Spine'"),
// or "" when a clip of `s` can join a set of `reference`: same names and
// parents, rest offsets within 1 cm (End Site markers, and joints marked in
// `animated_translation`, may differ freely).
std::string skeleton_difference(const Skeleton& reference, const Skeleton& s,
                                const std::vector<bool>& animated_translation = {});

}  // namespace penmime
