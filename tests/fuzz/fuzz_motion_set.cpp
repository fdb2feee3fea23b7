// Fuzz target: the motion-set database as untrusted input (DESIGN §3, §4).
// Each input is a list of row edits applied to a copy of a valid set (the
// seed set of scripts/fuzz, PENMIME_FUZZ_SET) with SQLite's CHECK constraints
// and foreign keys off, as a hand-edited file could hold them; the set is
// then opened and read the way `set info`, `set validate` and `export` read
// it. Refusals must be one line; nothing may crash.

#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "fuzz_checks.h"
#include "penmime/pipeline/import_error.h"
#include "penmime/pipeline/motion_set_db.h"
#include "penmime/pipeline/set_assembly.h"
#include "penmime/pipeline/set_edits.h"
#include "penmime/pipeline/set_validation.h"

namespace {

struct Column {
  const char* table;
  const char* name;
};

// Every column a reader interprets.
constexpr Column kColumns[] = {
    {"meta", "value"},      {"joint", "idx"},           {"joint", "name"},
    {"joint", "parent"},    {"joint", "offset_x"},      {"joint", "offset_y"},
    {"clip", "name"},       {"clip", "frame_time"},     {"clip", "frame_count"},
    {"clip", "frames"},     {"clip", "scales"},         {"example", "module_id"},
    {"example", "clip_id"}, {"example", "first_frame"}, {"example", "last_frame"},
    {"example", "name"},    {"keyframe", "frame"},      {"keyframe", "kind"},
    {"keyframe", "idx"},    {"parameter", "name"},      {"parameter", "value"},
    {"contact", "foot"},    {"contact", "first_frame"}, {"contact", "last_frame"},
    {"module", "kind"},     {"config", "key"},          {"config", "value"},
};

std::string g_seed;  // the seed set's bytes
std::string g_path;  // where each input's copy is written

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Reads the input as edits: [column][row][kind][8 payload bytes], repeated.
class Edits {
 public:
  Edits(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  bool next(const Column*& column, int& row, int& kind, int64_t& payload) {
    if (pos_ + 11 > size_) return false;
    column = &kColumns[data_[pos_] % std::size(kColumns)];
    row = data_[pos_ + 1];
    kind = data_[pos_ + 2];
    std::memcpy(&payload, data_ + pos_ + 3, 8);
    pos_ += 11;
    return true;
  }

 private:
  const uint8_t* data_;
  size_t size_, pos_ = 0;
};

// Binds the value of edit `kind` (a special number, text, a cut BLOB, NULL).
void bind_value(sqlite3_stmt* s, int kind, int64_t payload) {
  static const int64_t kIntegers[] = {0,
                                      1,
                                      -1,
                                      2147483647,
                                      2147483648LL,
                                      std::numeric_limits<int64_t>::max(),
                                      std::numeric_limits<int64_t>::min()};
  static const double kReals[] = {0.0, -0.0, 1e-300, 1e308, -1e308, INFINITY, -INFINITY};
  static const char* const kTexts[] = {"",     "locomotion",   "dance",    "left_down", "speed",
                                       "left", "filter_alpha", "\x1b[31m", "2"};
  switch (kind % 7) {
    case 0:
      sqlite3_bind_int64(s, 1, kIntegers[uint64_t(payload) % std::size(kIntegers)]);
      break;
    case 1:
      sqlite3_bind_int64(s, 1, payload % 4096);
      break;
    case 2:
      sqlite3_bind_double(s, 1, kReals[uint64_t(payload) % std::size(kReals)]);
      break;
    case 3: {
      double v;
      std::memcpy(&v, &payload, 8);
      sqlite3_bind_double(s, 1, v);
      break;
    }
    case 4:
      sqlite3_bind_text(s, 1, kTexts[uint64_t(payload) % std::size(kTexts)], -1, SQLITE_STATIC);
      break;
    case 5:
      sqlite3_bind_zeroblob(s, 1, int(uint64_t(payload) % 512));
      break;
    default:
      sqlite3_bind_null(s, 1);
  }
}

void apply_edits(const uint8_t* data, size_t size) {
  sqlite3* db = nullptr;
  if (sqlite3_open(g_path.c_str(), &db) != SQLITE_OK) std::abort();
  sqlite3_exec(db, "PRAGMA ignore_check_constraints = ON; PRAGMA foreign_keys = OFF", nullptr,
               nullptr, nullptr);
  Edits edits(data, size);
  const Column* column;
  int row, kind;
  int64_t payload;
  while (edits.next(column, row, kind, payload)) {
    const std::string table = column->table;
    const std::string sql =
        kind % 16 == 15 ? "DELETE FROM " + table + " WHERE rowid = (SELECT rowid FROM " + table +
                              " LIMIT 1 OFFSET " + std::to_string(row) + ") AND ?1 IS ?1"
                        : "UPDATE " + table + " SET " + column->name +
                              " = ?1 WHERE rowid = (SELECT rowid FROM " + table +
                              " LIMIT 1 OFFSET " + std::to_string(row) + ")";
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) continue;
    bind_value(s, kind, payload);
    sqlite3_step(s);  // a value the column's type refuses (STRICT) is no edit
    sqlite3_finalize(s);
  }
  sqlite3_exec(db, "PRAGMA wal_checkpoint(TRUNCATE)", nullptr, nullptr, nullptr);
  sqlite3_close(db);
}

// What `set info`, `set validate` and `export` read.
void read_set() {
  penmime::MotionSetDb set = penmime::MotionSetDb::open(g_path, false);
  set.name();
  set.skeleton();
  for (const penmime::ClipRecord& c : set.clips()) {
    penmime::fuzz::check_clip(set.load_clip(c.id));
    set.contacts(c.id);
  }
  for (const penmime::ExampleRecord& e : set.examples()) {
    set.keyframes(e.id);
    set.parameters(e.id);
  }
  set.config();
  set.mesh();
  penmime::validate_set(set);
  penmime::assemble_motion_set(set, 0);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* seed = std::getenv("PENMIME_FUZZ_SET");
  if (!seed) {
    std::fprintf(stderr,
                 "fuzz_motion_set: set PENMIME_FUZZ_SET to a .pmset.sqlite (scripts/fuzz does)\n");
    std::exit(2);
  }
  g_seed = read_file(seed);
  const char* tmp = std::getenv("TMPDIR");
  g_path = std::string(tmp ? tmp : "/tmp") + "/penmime-fuzz-set-" + std::to_string(::getpid()) +
           ".pmset.sqlite";
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  for (const char* suffix : {"-wal", "-shm"}) std::remove((g_path + suffix).c_str());
  std::ofstream(g_path, std::ios::binary | std::ios::trunc) << g_seed;
  apply_edits(data, size);
  try {
    read_set();
  } catch (const std::exception& e) {
    // Every refusal is one line; a damaged set must never end in bad_alloc.
    penmime::fuzz::check(dynamic_cast<const std::bad_alloc*>(&e) == nullptr,
                         "bad_alloc: a count was trusted");
    penmime::fuzz::check_one_line(e.what());
  }
  return 0;
}
