#include "penmime/pipeline/motion_set_db.h"

#include <unistd.h>

#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>

#include "penmime/input_limits.h"
#include "penmime/name_rules.h"
#include "penmime/pipeline/import_error.h"
#include "penmime/pipeline/set_integrity.h"
#include "schema_sql.h"  // generated from pipeline/sql/schema.sql: kSchemaSql

namespace penmime {
namespace {

static_assert(std::endian::native == std::endian::little,
              "clip BLOBs are little-endian float32 copied as they are");

constexpr int kFloatsPerJointFrame = 7;  // rotation w x y z, translation x y z

// Forward migrations: kMigrations[v] takes a file from version v to v + 1.
// Version 0 is an empty file; version 1 is schema.sql; 2 adds the skinned mesh;
// 3 the borrowed clips; 4 the edit history.
const char* const kMigrations[] = {kSchemaSql, kMigration2Sql, kMigration3Sql, kMigration4Sql};
static_assert(std::size(kMigrations) == kSchemaVersion);

std::vector<float> pack_frames(const Clip& clip) {
  std::vector<float> out;
  out.reserve(clip.rotations.size() * kFloatsPerJointFrame);
  for (size_t k = 0; k < clip.rotations.size(); ++k) {
    const Eigen::Quaternionf& q = clip.rotations[k];
    const Eigen::Vector3f& t = clip.translations[k];
    out.insert(out.end(), {q.w(), q.x(), q.y(), q.z(), t.x(), t.y(), t.z()});
  }
  return out;
}

template <typename T>
std::vector<T> floats_of(const std::vector<uint8_t>& bytes) {
  std::vector<T> out(bytes.size() / sizeof(T));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(T));
  return out;
}

// A BLOB of exactly `count` elements of T (Eigen fixed-size types are plain arrays).
template <typename T>
bool read_array(const std::vector<uint8_t>& bytes, size_t count, std::vector<T>& out) {
  if (bytes.size() != count * sizeof(T)) return false;
  out.resize(count);
  std::memcpy(static_cast<void*>(out.data()), bytes.data(), bytes.size());
  return true;
}

template <typename T>
void bind_array(Statement& s, int index, const std::vector<T>& values) {
  s.bind_blob(index, values.data(), values.size() * sizeof(T));
}

// Finite and no larger than `limit` in any coordinate.
bool within(const Eigen::Vector3f& v, double limit) {
  return (v.array().abs() <= float(limit)).all();  // false for NaN
}

const char* foot_name(Foot f) {
  return f == Foot::left ? "left" : "right";
}

// A database is untrusted input (DESIGN §3): every row is checked as it is
// read, and a row the schema's checks should have kept out says so.
[[noreturn]] void damaged(const std::string& path, const std::string& what) {
  throw DatabaseError(path + ": the set is damaged: " + what);
}

// An integer column that must lie in [low, high].
int bounded_int(const Statement& s, int column, int64_t low, int64_t high, const std::string& path,
                const std::string& what) {
  const int64_t v = s.integer(column);
  if (s.is_null(column) || v < low || v > high)
    damaged(path, what + " is " + (s.is_null(column) ? "missing" : std::to_string(v)));
  return static_cast<int>(v);
}

double finite_real(const Statement& s, int column, const std::string& path,
                   const std::string& what) {
  const double v = s.real(column);
  if (s.is_null(column) || !std::isfinite(v)) damaged(path, what + " is not a finite number");
  return v;
}

// A clip's frame time, within the limits (the engine divides by it).
double frame_time_of(const Statement& s, int column, const std::string& path,
                     const std::string& clip) {
  const double v = finite_real(s, column, path, clip + "'s frame time");
  if (!frame_time_in_range(v)) {
    char text[64];
    std::snprintf(text, sizeof text, "'s frame time %g s is outside 1e-4 to 10 s", v);
    damaged(path, clip + text);
  }
  return v;
}

// All of `text` as an int: std::stoi read '3 ' and '3abc' as 3.
std::optional<int> whole_number(const std::string& text) {
  int v = 0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, v);
  if (text.empty() || error != std::errc() || stop != end) return std::nullopt;
  return v;
}

template <typename T>
T named(std::optional<T> value, const std::string& text, const std::string& path,
        const std::string& what) {
  if (!value) damaged(path, what + " '" + text + "' is not one of the schema's");
  return *value;
}

// SQL without its comments and with each run of white space made one space:
// what SQLite runs of a CREATE statement, not how it was laid out.
std::string normalised_sql(const std::string& sql) {
  std::string out;
  for (size_t k = 0; k < sql.size(); ++k) {
    if (sql.compare(k, 2, "--") == 0) {
      k = sql.find('\n', k);
      if (k == std::string::npos) break;
    } else if (sql.compare(k, 2, "/*") == 0) {
      k = sql.find("*/", k + 2);
      if (k == std::string::npos) break;
      ++k;
      continue;
    }
    const bool space = std::isspace(static_cast<unsigned char>(sql[k]));
    if (space && (out.empty() || out.back() == ' ')) continue;
    out += space ? ' ' : sql[k];
  }
  if (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

// Each table's shape: STRICT or not, every column's name, declared type,
// NOT NULL and key position, and its CREATE statement (its CHECK and
// DEFAULT expressions). A file edited through writable_schema (a table made
// non-STRICT, a column retyped, renamed or gone) lets values of any type in,
// or fails later with SQLite's own words; a CHECK of its own runs on every
// write (one allocating a gigabyte a row).
std::map<std::string, std::string> table_shapes(Database& db) {
  std::map<std::string, std::string> out;
  Statement s = db.prepare(
      "SELECT t.name, t.strict || ': ' || (SELECT group_concat(c, ', ') FROM (SELECT name || ' ' "
      "|| type || ' ' || \"notnull\" || ' ' || pk AS c FROM pragma_table_xinfo(t.name) ORDER BY "
      "cid)), (SELECT sql FROM sqlite_master m WHERE m.type = 'table' AND m.name = t.name) FROM "
      "pragma_table_list t WHERE t.schema = 'main' AND t.type = 'table' AND t.name NOT LIKE "
      "'sqlite_%'");
  while (s.step()) out[s.text(0)] = s.text(1) + "\n" + normalised_sql(s.text(2));
  return out;
}

// Every index, trigger and view but SQLite's own (the indices of UNIQUE and
// PRIMARY KEY columns): its type, table and SQL.
std::map<std::string, std::string> schema_objects(Database& db) {
  std::map<std::string, std::string> out;
  Statement s = db.prepare(
      "SELECT name, type || ' on ' || tbl_name || ': ' || sql FROM sqlite_master WHERE type IN "
      "('index', 'trigger', 'view') AND sql IS NOT NULL");
  while (s.step()) out[s.text(0)] = s.text(1);
  return out;
}

struct SchemaShape {
  std::map<std::string, std::string> tables, objects;
};

// The shapes the migrations up to `version` make, from a set built in memory once.
const SchemaShape& schema_shape(int version = kSchemaVersion) {
  static const std::vector<SchemaShape> shapes = [] {
    std::vector<SchemaShape> out;
    Database db(":memory:", Database::Mode::create);
    for (const char* migration : kMigrations) {
      db.exec(migration);
      out.push_back({table_shapes(db), schema_objects(db)});
    }
    return out;
  }();
  return shapes[version - 1];
}

void check_tables(Database& db, const SchemaShape& schema) {
  const std::map<std::string, std::string> found = table_shapes(db);
  for (const auto& [table, shape] : schema.tables) {
    const auto it = found.find(table);
    if (it == found.end()) damaged(db.path(), "its table '" + table + "' is missing");
    if (it->second != shape)
      damaged(db.path(), "its table '" + table +
                             "' differs from the schema's (STRICT, its columns, their types or "
                             "constraints)");
  }
}

// A trigger or view runs the file's own SQL when penmime writes, and an index
// penmime does not make changes what a write does (a UNIQUE one turned `set
// config`'s insert into an update of another key).
void check_objects(Database& db, const SchemaShape& schema) {
  for (const auto& [name, object] : schema_objects(db)) {
    const auto it = schema.objects.find(name);
    if (it != schema.objects.end() && it->second == object) continue;
    damaged(db.path(),
            "'" + name + "' is " +
                (object.starts_with("index") ? "an index penmime does not make"
                                             : "a trigger or view penmime does not make"));
  }
}

void check_schema_shape(Database& db, const SchemaShape& schema) {
  check_tables(db, schema);
  check_objects(db, schema);
}

// Migrates a set of `version` inside a transaction left open: the command's
// first edit commits it with the edit (a Transaction joins it), and a command
// that refuses the set or edits nothing leaves the file as it was.
void migrate(Database& db, int version) {
  db.exec("BEGIN IMMEDIATE");
  for (int v = version; v < kSchemaVersion; ++v) db.exec(kMigrations[v]);
  db.prepare("UPDATE meta SET value = ? WHERE key = 'schema_version'")
      .bind(1, std::to_string(kSchemaVersion))
      .run();
  check_schema_shape(db, schema_shape());
}

// SQLite opens a set's -wal, -shm and -journal by name: it writes through a
// link, blocks on or deletes a FIFO, and fails on a folder in its own words.
// Only a regular file, or none, is left to it, and nothing is removed.
void check_side_files(const std::string& path) {
  for (const char* suffix : kSideFileSuffixes) {
    std::error_code error;
    const std::filesystem::file_status side = std::filesystem::symlink_status(path + suffix, error);
    if (std::filesystem::exists(side) && !std::filesystem::is_regular_file(side))
      throw ImportError(path + ": its side file " + path + suffix +
                        " is not a regular file (a link, folder or FIFO); remove it");
  }
}

// Why the file at `path` is no SQLite database SQLite could open without
// changing it, or "": SQLite would take an empty file for a new database
// (and write its first page), a truncated one for a damaged one only after
// making its -wal and -shm. Read before anything opens the set.
std::string database_file_problem(const std::string& path) {
  std::error_code error;
  const uintmax_t size = std::filesystem::file_size(path, error);
  if (error) return "cannot read its size";
  if (size == 0) return "the file is empty";
  if (size < 512) return std::to_string(size) + " bytes, shorter than one database page";
  unsigned char header[96] = {};
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) return "the file cannot be opened";
  const size_t got = std::fread(header, 1, sizeof header, file);
  std::fclose(file);
  if (got != sizeof header || std::memcmp(header, "SQLite format 3", 16) != 0)
    return "no SQLite header";
  const auto be32 = [&](int at) {
    return uint32_t(header[at]) << 24 | uint32_t(header[at + 1]) << 16 |
           uint32_t(header[at + 2]) << 8 | header[at + 3];
  };
  const unsigned stored = unsigned(header[16]) << 8 | header[17];
  const uintmax_t page = stored == 1 ? 65536 : stored;
  if (page < 512 || !std::has_single_bit(page)) return "its page size is not one SQLite uses";
  if (size % page != 0)
    return std::to_string(size) + " bytes, not a whole number of its " + std::to_string(page) +
           "-byte pages (truncated?)";
  // The page count the header gives is valid when its version number matches
  // the change counter, and is the file's own when no -wal holds newer pages.
  const uintmax_t pages = be32(28);
  if (be32(92) == be32(24) && !std::filesystem::exists(path + "-wal", error) && pages * page > size)
    return std::to_string(size) + " bytes, shorter than the " + std::to_string(pages * page) +
           " its header gives (truncated?)";
  return "";
}

}  // namespace

void check_writable_location(const std::string& path) {
  const std::filesystem::path p(path);
  const std::string folder = p.parent_path().empty() ? "." : p.parent_path().string();
  // SQLite writes the set, its -wal and -shm beside it: both must be writable.
  for (const std::string& target : {folder, path}) {
    if (target == path && !std::filesystem::exists(path)) continue;
    if (::access(target.c_str(), W_OK) == 0) continue;
    if (errno == EROFS)
      throw DatabaseError(path +
                          ": the set is on a read-only file system; copy it elsewhere to "
                          "change it");
    if (errno == EACCES)
      throw DatabaseError(path + ": read-only: " + (target == path ? "the set" : "its folder") +
                          " cannot be written (permissions)");
  }
}

MotionSetDb MotionSetDb::create(const std::string& path, const std::string& name) {
  if (path.empty()) throw ImportError("the motion set's path is empty");
  // A link (dangling or not) is never replaced by the new set.
  if (std::filesystem::exists(std::filesystem::symlink_status(path)))
    throw ImportError(path + ": already exists");
  if (const std::string problem = name_problem(name); !problem.empty())
    throw ImportError(path + ": the set's name " + problem);
  check_writable_location(path);
  // Built under a temporary name and renamed, so a crash leaves no half-made set
  // and a failure (a full disk) nothing at all.
  const std::string temp = path + ".tmp-new";
  const auto remove_temporaries = [&] {
    std::error_code ignored;
    for (const char* suffix : kDatabaseFileSuffixes)
      std::filesystem::remove(temp + suffix, ignored);
  };
  remove_temporaries();
  try {
    Database db(temp, Database::Mode::create);
    Transaction t(db);
    for (const char* migration : kMigrations) db.exec(migration);
    db.prepare(
          "INSERT INTO meta(key, value) VALUES ('schema_version', ?), ('name', ?), ('created_by', "
          "?)")
        .bind(1, std::to_string(kSchemaVersion))
        .bind(2, name)
        .bind(3, "penmime " PENMIME_VERSION)
        .run();
    t.commit();
    db.exec("PRAGMA wal_checkpoint(TRUNCATE)");
  } catch (...) {
    remove_temporaries();
    throw;
  }
  std::error_code error;
  std::filesystem::rename(temp, path, error);
  std::filesystem::remove(temp + "-wal");
  std::filesystem::remove(temp + "-shm");
  if (error) {
    remove_temporaries();
    throw DatabaseError(path + ": cannot create the set: " + error.message());
  }
  return open(path, true);
}

MotionSetDb MotionSetDb::open(const std::string& path, bool writable) {
  if (!std::filesystem::is_regular_file(path))
    throw ImportError(
        path + (std::filesystem::exists(path) ? ": not a regular file" : ": no such motion set"));
  check_side_files(path);
  if (const std::string problem = database_file_problem(path); !problem.empty())
    throw ImportError(path + ": not a penmime motion set, or a damaged one: " + problem);
  if (writable) check_writable_location(path);
  // A refused set leaves no side file SQLite made for it: a damaged page can
  // keep SQLite from removing its own -wal and -shm when it closes. None was
  // there, so no other connection has the set open.
  std::vector<std::string> absent;
  for (const char* suffix : kSideFileSuffixes) {
    std::error_code error;
    if (!std::filesystem::exists(std::filesystem::symlink_status(path + suffix, error)))
      absent.push_back(path + suffix);
  }
  try {
    MotionSetDb set(std::make_unique<Database>(
        path, writable ? Database::Mode::read_write : Database::Mode::read_only));
    set.check_schema(writable);
    check_set_integrity(set);
    return set;
  } catch (...) {
    // The connection is closed by now: `set` went with the unwinding.
    for (const std::string& side : absent) {
      std::error_code error;
      if (std::filesystem::is_regular_file(std::filesystem::symlink_status(side, error)))
        std::filesystem::remove(side, error);
    }
    throw;
  }
}

void MotionSetDb::check_schema(bool writable) {
  std::optional<std::string> text;
  try {
    Statement s = db_->prepare("SELECT value FROM meta WHERE key = 'schema_version'");
    if (s.step()) text = s.text(0);
  } catch (const DatabaseError&) {
    throw ImportError(path() + ": not a penmime motion set");
  }
  const std::optional<int> number = text ? whole_number(*text) : 0;
  if (!number) damaged(path(), "its schema_version '" + *text + "' is not a whole number");
  const int version = *number;
  if (version < 1) throw ImportError(path() + ": not a penmime motion set (no schema_version)");
  if (version > kSchemaVersion)
    throw ImportError(path() + ": schema version " + std::to_string(version) +
                      " is newer than this penmime understands (" + std::to_string(kSchemaVersion) +
                      "); update penmime");
  // Before anything is written: a trigger of the file's would run in the migration.
  check_schema_shape(*db_, schema_shape(version));
  if (version == kSchemaVersion) return;
  if (!writable)
    throw DatabaseError(path() + ": schema version " + std::to_string(version) +
                        " needs migrating; open it with a command that writes");
  migrate(*db_, version);
}

std::string MotionSetDb::name() {
  Statement s = db_->prepare("SELECT value FROM meta WHERE key = 'name'");
  return s.step() ? s.text(0) : std::string();
}

Skeleton MotionSetDb::skeleton() {
  Skeleton sk;
  Statement s =
      db_->prepare("SELECT name, parent, offset_x, offset_y, offset_z FROM joint ORDER BY idx");
  while (s.step()) {
    const int j = sk.joint_count();
    const std::string what = "joint " + std::to_string(j);
    if (j == kMaxJoints) damaged(path(), "more than " + std::to_string(kMaxJoints) + " joints");
    sk.names.push_back(s.text(0));
    sk.parents.push_back(j == 0 ? -1 : bounded_int(s, 1, 0, j - 1, path(), what + "'s parent"));
    if (j == 0 && !s.is_null(1)) damaged(path(), "joint 0 has a parent");
    sk.rest_offsets.emplace_back(finite_real(s, 2, path(), what + "'s offset"),
                                 finite_real(s, 3, path(), what + "'s offset"),
                                 finite_real(s, 4, path(), what + "'s offset"));
    if (!within(sk.rest_offsets.back(), kMaxDistance))
      damaged(path(), what + "'s offset is beyond ±10000 m");
  }
  return sk;
}

std::string MotionSetDb::skeleton_mismatch(const Skeleton& s) {
  const Skeleton set = skeleton();
  return set.names.empty() ? "" : skeleton_difference(set, s);
}

std::string skeleton_difference(const Skeleton& set, const Skeleton& s,
                                const std::vector<bool>& animated_translation) {
  const int n = std::min(set.joint_count(), s.joint_count());
  for (int j = 0; j < n; ++j) {
    if (s.names[j] != set.names[j])
      return "joint " + std::to_string(j) + " is '" + s.names[j] + "', the set's is '" +
             set.names[j] + "'";
    if (s.parents[j] != set.parents[j])
      return "joint '" + s.names[j] + "' has another parent than in the set";
    // Bone lengths may differ by a few millimetres between takes (Bandai's
    // files differ by 0.4 mm); End Site markers may differ freely, and so may
    // the offset of a joint whose animated translation replaces it.
    const bool free = s.names[j].ends_with("_end") ||
                      (size_t(j) < animated_translation.size() && animated_translation[j]);
    if (!free && (s.rest_offsets[j] - set.rest_offsets[j]).norm() > 0.01f)
      return "joint '" + s.names[j] + "' has a rest offset more than 1 cm from the set's";
  }
  if (s.joint_count() != set.joint_count())
    return "it has " + std::to_string(s.joint_count()) + " joints, the set has " +
           std::to_string(set.joint_count()) +
           (s.joint_count() > n ? " (first extra joint '" + s.names[n] + "')"
                                : " (first missing joint '" + set.names[n] + "')");
  return "";
}

static ClipRecord clip_record(const Statement& s, const std::string& path) {
  const std::string what = "clip " + std::to_string(s.integer(0));
  const double frame_time = frame_time_of(s, 4, path, what);
  return {s.integer(0), s.text(1),
          s.text(2),    s.text(3),
          frame_time,   bounded_int(s, 5, 1, kMaxFrames, path, what + "'s frame count")};
}

static constexpr const char* kClipColumns =
    "SELECT id, name, source_path, content_hash, frame_time, frame_count FROM clip ";

std::optional<ClipRecord> MotionSetDb::find_clip(const std::string& content_hash,
                                                 const std::string& name) {
  Statement s = db_->prepare(std::string(kClipColumns) + "WHERE content_hash = ? AND name = ?");
  s.bind(1, content_hash).bind(2, name);
  if (!s.step()) return std::nullopt;
  return clip_record(s, path());
}

std::optional<ClipRecord> MotionSetDb::find_clip(const std::string& name_or_id) {
  Statement s = db_->prepare(std::string(kClipColumns) +
                             "WHERE name = ? OR CAST(id AS TEXT) = ? ORDER BY id");
  s.bind(1, name_or_id).bind(2, name_or_id);
  if (!s.step()) return std::nullopt;
  return clip_record(s, path());
}

int64_t MotionSetDb::insert_clip(const Clip& clip, const std::string& source_path,
                                 const std::string& content_hash,
                                 const std::string& world_frame_json) {
  // The check every later open makes: a clip it would refuse never goes in
  // (the travel added from the feet, say, can carry a root past the bound).
  check_clip_values(clip, source_path);
  if (skeleton().names.empty()) {
    Statement s = db_->prepare(
        "INSERT INTO joint(idx, name, parent, offset_x, offset_y, offset_z) VALUES (?, ?, ?, ?, ?, "
        "?)");
    const Skeleton& sk = clip.skeleton;
    for (int j = 0; j < sk.joint_count(); ++j) {
      s.bind(1, int64_t{j}).bind(2, sk.names[j]);
      if (sk.parents[j] < 0)
        s.bind_null(3);
      else
        s.bind(3, int64_t{sk.parents[j]});
      s.bind(4, double(sk.rest_offsets[j].x())).bind(5, double(sk.rest_offsets[j].y()));
      s.bind(6, double(sk.rest_offsets[j].z())).run();
    }
  }
  const std::vector<float> frames = pack_frames(clip);
  Statement s = db_->prepare(
      "INSERT INTO clip(name, source_path, content_hash, frame_time, frame_count, frames, scales, "
      "world_frame) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
  s.bind(1, clip.name).bind(2, source_path).bind(3, content_hash).bind(4, clip.frame_time);
  s.bind(5, int64_t{clip.frame_count}).bind_blob(6, frames.data(), frames.size() * sizeof(float));
  if (clip.has_scales())
    s.bind_blob(7, clip.scales.data(), clip.scales.size() * sizeof(Eigen::Vector3f));
  else
    s.bind_null(7);
  s.bind(8, world_frame_json).run();
  return db_->last_insert_id();
}

std::vector<ClipRecord> MotionSetDb::clips() {
  std::vector<ClipRecord> out;
  Statement s = db_->prepare(std::string(kClipColumns) + "ORDER BY id");
  while (s.step()) out.push_back(clip_record(s, path()));
  return out;
}

Clip MotionSetDb::load_clip(int64_t clip_id) {
  Statement s =
      db_->prepare("SELECT name, frame_time, frame_count, frames, scales FROM clip WHERE id = ?");
  s.bind(1, clip_id);
  if (!s.step()) throw DatabaseError(path() + ": no clip " + std::to_string(clip_id));
  const std::string what = "clip " + std::to_string(clip_id);
  Clip clip;
  clip.name = s.text(0);
  clip.skeleton = skeleton();
  clip.frame_time = frame_time_of(s, 1, path(), what);
  const int frames = bounded_int(s, 2, 1, kMaxFrames, path(), what + "'s frame count");
  // Sizes are checked before anything is allocated for them.
  const size_t poses = size_t(frames) * size_t(clip.skeleton.joint_count());
  if (clip.skeleton.joint_count() == 0 || double(poses) > kMaxClipSamples)
    damaged(path(), what + " has " + std::to_string(frames) + " frames of " +
                        std::to_string(clip.skeleton.joint_count()) + " joints");
  const std::vector<uint8_t> blob = s.blob(3);
  if (blob.size() != poses * kFloatsPerJointFrame * sizeof(float))
    damaged(path(), what + " has a frames BLOB of a wrong size");
  clip.allocate(frames, !s.is_null(4));
  const std::vector<float> packed = floats_of<float>(blob);
  for (size_t k = 0; k < clip.rotations.size(); ++k) {
    const float* v = &packed[k * kFloatsPerJointFrame];
    clip.rotations[k] = Eigen::Quaternionf(v[0], v[1], v[2], v[3]);
    clip.translations[k] = Eigen::Vector3f(v[4], v[5], v[6]);
  }
  if (clip.has_scales()) {
    const std::vector<uint8_t> bytes = s.blob(4);
    if (bytes.size() != clip.scales.size() * sizeof(Eigen::Vector3f))
      damaged(path(), what + " has a scales BLOB of a wrong size");
    std::memcpy(clip.scales.data(), bytes.data(), bytes.size());
  }
  if (const std::string problem = clip_values_problem(clip); !problem.empty())
    damaged(path(), what + " has " + problem);
  return clip;
}

int64_t MotionSetDb::module_id(ModuleKind kind) {
  const std::string name(module_name(kind));
  db_->prepare("INSERT OR IGNORE INTO module(kind) VALUES (?)").bind(1, name).run();
  Statement s = db_->prepare("SELECT id FROM module WHERE kind = ?");
  s.bind(1, name);
  s.step();
  return s.integer(0);
}

std::vector<ModuleKind> MotionSetDb::modules() {
  std::vector<ModuleKind> out;
  Statement s = db_->prepare("SELECT kind FROM module ORDER BY id");
  while (s.step()) out.push_back(named(parse_module(s.text(0)), s.text(0), path(), "module kind"));
  return out;
}

int64_t MotionSetDb::insert_example(const std::string& name, ModuleKind module, int64_t clip_id,
                                    int first_frame, int last_frame) {
  const int64_t module_row = module_id(module);
  db_->prepare(
         "INSERT INTO example(name, module_id, clip_id, first_frame, last_frame) VALUES (?, ?, ?, "
         "?, ?)")
      .bind(1, name)
      .bind(2, module_row)
      .bind(3, clip_id)
      .bind(4, int64_t{first_frame})
      .bind(5, int64_t{last_frame})
      .run();
  return db_->last_insert_id();
}

// Examples whose module or clip row is missing drop out of the joins; the
// clip's frame count bounds the example's frames.
static constexpr const char* kExampleColumns =
    "SELECT e.id, e.name, m.kind, e.clip_id, e.first_frame, e.last_frame, c.frame_count FROM "
    "example e JOIN module m ON m.id = e.module_id JOIN clip c ON c.id = e.clip_id ";

static ExampleRecord example_record(const Statement& s, const std::string& path) {
  const std::string what = "example '" + s.text(1) + "'";
  const int clip_frames = bounded_int(s, 6, 1, kMaxFrames, path, what + "'s clip frame count");
  const int first = bounded_int(s, 4, 0, clip_frames - 1, path, what + "'s first frame");
  const int last =
      bounded_int(s, 5, first + 1, clip_frames - 1, path,
                  what + "'s last frame (its clip has " + std::to_string(clip_frames) + " frames)");
  return {s.integer(0),
          s.text(1),
          named(parse_module(s.text(2)), s.text(2), path, what + "'s module kind"),
          s.integer(3),
          first,
          last};
}

std::vector<ExampleRecord> MotionSetDb::examples() {
  std::vector<ExampleRecord> out;
  Statement s = db_->prepare(std::string(kExampleColumns) + "ORDER BY m.id, e.id");
  while (s.step()) out.push_back(example_record(s, path()));
  return out;
}

std::optional<ExampleRecord> MotionSetDb::find_example(const std::string& name) {
  Statement s = db_->prepare(std::string(kExampleColumns) + "WHERE e.name = ?");
  s.bind(1, name);
  if (!s.step()) return std::nullopt;
  return example_record(s, path());
}

void MotionSetDb::update_example(const ExampleRecord& e) {
  const int64_t module_row = module_id(e.module);
  db_->prepare(
         "UPDATE example SET module_id = ?, clip_id = ?, first_frame = ?, last_frame = ? WHERE "
         "id = ?")
      .bind(1, module_row)
      .bind(2, e.clip_id)
      .bind(3, int64_t{e.first_frame})
      .bind(4, int64_t{e.last_frame})
      .bind(5, e.id)
      .run();
}

void MotionSetDb::delete_example(int64_t example_id) {
  // Its keyframes and parameters go with it (ON DELETE CASCADE).
  db_->prepare("DELETE FROM example WHERE id = ?").bind(1, example_id).run();
}

std::vector<ClipKeyframe> MotionSetDb::keyframes(int64_t example_id) {
  std::vector<ClipKeyframe> out;
  Statement s = db_->prepare("SELECT frame, kind FROM keyframe WHERE example_id = ? ORDER BY idx");
  s.bind(1, example_id);
  const std::string what = "a keyframe of example " + std::to_string(example_id);
  while (s.step())
    out.push_back({finite_real(s, 0, path(), what),
                   named(parse_keyframe(s.text(1)), s.text(1), path(), what + "'s kind")});
  return out;
}

void MotionSetDb::replace_keyframes(int64_t example_id,
                                    const std::vector<ClipKeyframe>& keyframes) {
  // Rows that stay as they were are not written: the history records what changed.
  Statement s = db_->prepare(
      "INSERT INTO keyframe(example_id, idx, frame, kind) VALUES (?, ?, ?, ?) ON "
      "CONFLICT(example_id, idx) DO UPDATE SET frame = excluded.frame, kind = excluded.kind");
  for (size_t k = 0; k < keyframes.size(); ++k)
    s.bind(1, example_id)
        .bind(2, static_cast<int64_t>(k))
        .bind(3, keyframes[k].frame)
        .bind(4, keyframe_name(keyframes[k].kind))
        .run();
  db_->prepare("DELETE FROM keyframe WHERE example_id = ? AND idx >= ?")
      .bind(1, example_id)
      .bind(2, static_cast<int64_t>(keyframes.size()))
      .run();
}

std::vector<ParameterRecord> MotionSetDb::parameters(int64_t example_id) {
  std::vector<ParameterRecord> out;
  Statement s =
      db_->prepare("SELECT name, value, source FROM parameter WHERE example_id = ? ORDER BY name");
  s.bind(1, example_id);
  const std::string what = "a parameter of example " + std::to_string(example_id);
  while (s.step()) {
    const double value = finite_real(s, 1, path(), what + "'s value");
    if (const std::string problem = parameter_value_problem(value); !problem.empty())
      damaged(path(), what + ": " + problem);
    out.push_back(
        {named(parse_parameter(s.text(0)), s.text(0), path(), what), value, s.text(2) == "manual"});
  }
  return out;
}

void MotionSetDb::set_parameter(int64_t example_id, Parameter name, double value, bool manual) {
  const char* sql =
      manual
          ? "INSERT INTO parameter(example_id, name, value, source) VALUES (?, ?, ?, 'manual') "
            "ON CONFLICT(example_id, name) DO UPDATE SET value = excluded.value, source = 'manual'"
          : "INSERT INTO parameter(example_id, name, value, source) VALUES (?, ?, ?, 'computed') "
            "ON CONFLICT(example_id, name) DO UPDATE SET value = excluded.value WHERE source = "
            "'computed'";
  db_->prepare(sql).bind(1, example_id).bind(2, parameter_name(name)).bind(3, value).run();
}

void MotionSetDb::delete_parameter(int64_t example_id, Parameter name) {
  db_->prepare("DELETE FROM parameter WHERE example_id = ? AND name = ?")
      .bind(1, example_id)
      .bind(2, std::string(parameter_name(name)))
      .run();
}

std::vector<FootContact> MotionSetDb::contacts(int64_t clip_id) {
  std::vector<FootContact> out;
  Statement s = db_->prepare(
      "SELECT foot, first_frame, last_frame FROM contact WHERE clip_id = ? ORDER BY first_frame, "
      "foot");
  s.bind(1, clip_id);
  const std::string what = "a contact of clip " + std::to_string(clip_id);
  while (s.step()) {
    const int first = bounded_int(s, 1, 0, kMaxFrames, path(), what + "'s first frame");
    const std::string foot = s.text(0);
    if (foot != "left" && foot != "right") damaged(path(), what + " is of foot '" + foot + "'");
    out.push_back({foot == "left" ? Foot::left : Foot::right, first,
                   bounded_int(s, 2, first, kMaxFrames, path(), what + "'s last frame")});
  }
  return out;
}

void MotionSetDb::replace_contacts(int64_t clip_id, const std::vector<FootContact>& contacts) {
  // Rows that stay as they were are not written: the history records what changed.
  std::set<std::pair<std::string, int64_t>> kept;
  for (const FootContact& c : contacts) kept.emplace(foot_name(c.foot), c.first_frame);
  std::vector<std::pair<std::string, int64_t>> gone;
  Statement old = db_->prepare("SELECT foot, first_frame FROM contact WHERE clip_id = ?");
  old.bind(1, clip_id);
  while (old.step())
    if (!kept.count({old.text(0), old.integer(1)})) gone.emplace_back(old.text(0), old.integer(1));
  Statement remove =
      db_->prepare("DELETE FROM contact WHERE clip_id = ? AND foot = ? AND first_frame = ?");
  for (const auto& [foot, first] : gone) {
    remove.bind(1, clip_id).bind(2, foot).bind(3, first).run();
  }
  Statement s = db_->prepare(
      "INSERT INTO contact(clip_id, foot, first_frame, last_frame) VALUES (?, ?, ?, ?) ON "
      "CONFLICT(clip_id, foot, first_frame) DO UPDATE SET last_frame = excluded.last_frame");
  for (const FootContact& c : contacts)
    s.bind(1, clip_id)
        .bind(2, foot_name(c.foot))
        .bind(3, int64_t{c.first_frame})
        .bind(4, int64_t{c.last_frame})
        .run();
}

std::optional<SkinnedMesh> MotionSetDb::mesh() {
  Statement s = db_->prepare(
      "SELECT vertex_count, index_count, positions, normals, joints, weights, indices, "
      "inverse_binds FROM mesh");
  if (!s.step()) return std::nullopt;
  SkinnedMesh m;
  const size_t vertices = static_cast<size_t>(s.integer(0));
  const size_t indices = static_cast<size_t>(s.integer(1));
  const size_t joints = static_cast<size_t>(skeleton().joint_count());
  const bool whole =
      read_array(s.blob(2), vertices, m.positions) && read_array(s.blob(3), vertices, m.normals) &&
      read_array(s.blob(4), vertices, m.joints) && read_array(s.blob(5), vertices, m.weights) &&
      read_array(s.blob(6), indices, m.indices) && read_array(s.blob(7), joints, m.inverse_binds);
  const std::string problem = whole ? skinned_mesh_problem(m, int(joints)) : "a wrong BLOB size";
  if (!problem.empty()) damaged(path(), "its mesh: " + problem);
  return m;
}

void MotionSetDb::insert_mesh(const SkinnedMesh& mesh, const std::string& source_path,
                              const std::string& content_hash) {
  const std::string problem = skinned_mesh_problem(mesh, skeleton().joint_count());
  if (!problem.empty())
    throw DatabaseError(path() + ": the mesh of " + source_path +
                        " does not fit the set: " + problem);
  Statement s = db_->prepare(
      "INSERT INTO mesh(id, source_path, content_hash, vertex_count, index_count, positions, "
      "normals, joints, weights, indices, inverse_binds) VALUES (1, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  s.bind(1, source_path).bind(2, content_hash);
  s.bind(3, static_cast<int64_t>(mesh.vertex_count()));
  s.bind(4, static_cast<int64_t>(mesh.indices.size()));
  bind_array(s, 5, mesh.positions);
  bind_array(s, 6, mesh.normals);
  bind_array(s, 7, mesh.joints);
  bind_array(s, 8, mesh.weights);
  bind_array(s, 9, mesh.indices);
  bind_array(s, 10, mesh.inverse_binds);
  s.run();
}

std::string MotionSetDb::mesh_source_hash() {
  Statement s = db_->prepare("SELECT content_hash FROM mesh");
  return s.step() ? s.text(0) : std::string();
}

InterfaceConfig MotionSetDb::config() {
  InterfaceConfig config;
  Statement s = db_->prepare("SELECT key, value FROM config");
  while (s.step())
    for (const InterfaceConfigField& f : kInterfaceConfigFields)
      if (f.name == s.text(0)) {
        if (const std::string problem = config_value_problem(f.name, s.real(1)); !problem.empty())
          damaged(path(), "config: " + problem);
        config.*f.member = static_cast<float>(s.real(1));
      }
  return config;
}

bool MotionSetDb::set_config(const std::string& key, double value) {
  if (std::none_of(std::begin(kInterfaceConfigFields), std::end(kInterfaceConfigFields),
                   [&](const InterfaceConfigField& f) { return f.name == key; }))
    return false;
  db_->prepare(
         "INSERT INTO config(key, value) VALUES (?, ?) ON CONFLICT(key) DO UPDATE SET value = "
         "excluded.value")
      .bind(1, key)
      .bind(2, value)
      .run();
  return true;
}

}  // namespace penmime
