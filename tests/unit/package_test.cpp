// The runtime package: write -> load reproduces the set exactly; truncated,
// corrupted or hostile packages are refused with a reason and never crash.
// Also the blend basis it stores (fit + evaluation) and the leave-one-out error.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <Eigen/Geometry>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <future>
#include <numeric>
#include <random>
#include <utility>

#include "penmime.h"
#include "penmime/blend_weights.h"
#include "penmime/input_limits.h"
#include "penmime/package.h"
#include "penmime/pipeline/blend_basis_fit.h"
#include "penmime/pipeline/leave_one_out.h"
#include "penmime/pipeline/package_writer.h"
#include "penmime/pose_blend.h"

namespace penmime {
namespace {

using Eigen::AngleAxisf;
using Eigen::Quaternionf;
using Eigen::Vector3f;

// Hips, spine, head, left leg, right leg.
Skeleton five_joints() {
  Skeleton s;
  s.names = {"Hips", "Spine", "Head", "LeftLeg", "RightLeg"};
  s.parents = {-1, 0, 1, 0, 0};
  s.rest_offsets = {Vector3f(0, 0.9f, 0), Vector3f(0, 0.2f, 0), Vector3f(0, 0.4f, 0),
                    Vector3f(0.1f, -0.1f, 0), Vector3f(-0.1f, -0.1f, 0)};
  return s;
}

const Vector3f kAxes[5] = {Vector3f::UnitX(), Vector3f::UnitX(), Vector3f(0, 1, 1).normalized(),
                           Vector3f::UnitX(), Vector3f(1, 0, 1).normalized()};

// An example whose pose at phase s in [0, 1] is linear in `p` (angles about
// fixed axes, translations): every example has the same frame count, so equal
// phases fall on equal fractional frames. `bump` adds a non-linear offset.
Example linear_example(const std::string& name, const Skeleton& skeleton, float p,
                       const std::vector<KeyframeKind>& sequence, float bump = 0, int frames = 31) {
  Example e;
  e.name = name;
  e.motion.name = name + "_clip";
  e.motion.skeleton = skeleton;
  const double duration = 1.0 + 0.25 * p;
  e.motion.frame_time = duration / (frames - 1);
  e.motion.allocate(frames, false);
  for (int f = 0; f < frames; ++f) {
    const float s = float(f) / (frames - 1);
    for (int j = 0; j < 5; ++j) {
      const float angle =
          (0.2f + 0.1f * j + 0.3f * p) * std::sin(2 * float(M_PI) * s + j) + bump * std::sin(7 * s);
      e.motion.rotations[f * 5 + j] = Quaternionf(AngleAxisf(angle, kAxes[j]));
      e.motion.translations[f * 5 + j] = skeleton.rest_offsets[j];
    }
    e.motion.translations[f * 5] = Vector3f(0, 0.9f - 0.05f * p, 1.2f * p * s * float(duration));
  }
  for (size_t k = 0; k < sequence.size(); ++k)
    e.keyframes.push_back({sequence[k], float(duration * k / (sequence.size() - 1))});
  e.contacts = {{Foot::left, 0.0f, float(duration * 0.4)},
                {Foot::right, float(duration * 0.5), float(duration)}};
  e.parameters = {p};
  return e;
}

Module make_module(ModuleKind kind, const Skeleton& skeleton, const std::vector<float>& params,
                   std::vector<KeyframeKind> sequence, int frames = 31) {
  Module m;
  m.kind = kind;
  m.parameters = {Parameter::angle};
  m.keyframe_sequence = sequence;
  m.exit_keyframes = {0, int(sequence.size()) - 1};
  for (size_t i = 0; i < params.size(); ++i)
    m.examples.push_back(linear_example(std::string(module_name(kind)) + std::to_string(i),
                                        skeleton, params[i], sequence, 0, frames));
  return m;
}

std::vector<std::vector<float>> parameter_vectors(const Module& m) {
  std::vector<std::vector<float>> v;
  for (const Example& e : m.examples) v.push_back(e.parameters);
  return v;
}

// Two modules of three distinct examples; the jump has two parameters and one
// example with scales. Few frames keep the every-byte tests quick.
MotionSet small_set() {
  MotionSet set;
  set.skeleton = five_joints();
  set.pelvis = 0;
  set.facing_in_pelvis = Vector3f(0, 0, 1);
  set.legs[0] = {3, -1, -1, -1};
  set.legs[1] = {4, -1, -1, -1};
  using K = KeyframeKind;
  set.modules.push_back(make_module(ModuleKind::turn_left, set.skeleton, {30, 90, 180},
                                    {K::right_down, K::left_down, K::right_down}, 9));
  Module jump =
      make_module(ModuleKind::jump, set.skeleton, {0.5f, 1.5f, 3.0f}, {K::takeoff, K::landing}, 7);
  jump.parameters = {Parameter::speed, Parameter::height};
  for (size_t i = 0; i < jump.examples.size(); ++i)
    jump.examples[i].parameters.push_back(0.2f * i * i);
  Clip& scaled = jump.examples[1].motion;
  scaled.scales.assign(scaled.rotations.size(), Vector3f(1, 1.1f, 0.9f));
  scaled.root_parent = Eigen::Translation3f(1, 0, -2) * AngleAxisf(0.5f, Vector3f::UnitY());
  set.modules.push_back(jump);
  for (Module& m : set.modules) m.basis = fit_blend_basis(parameter_vectors(m));
  set.config.speed_gain = 0.03f;
  set.config.turn_angle_threshold = 135;
  set.provenance = {0x1234abcd5678ef01ull, 1700000000, "penmime 0.1.0", "test set"};
  return set;
}

void expect_equal(const Clip& a, const Clip& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.frame_time, b.frame_time);
  EXPECT_EQ(a.frame_count, b.frame_count);
  EXPECT_EQ(a.skeleton.names, b.skeleton.names);
  ASSERT_EQ(a.rotations.size(), b.rotations.size());
  for (size_t i = 0; i < a.rotations.size(); ++i)
    ASSERT_EQ(a.rotations[i].coeffs(), b.rotations[i].coeffs()) << i;
  EXPECT_EQ(a.translations, b.translations);
  EXPECT_EQ(a.scales, b.scales);
  EXPECT_EQ(a.root_parent.matrix(), b.root_parent.matrix());
}

void expect_equal(const Module& a, const Module& b) {
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.parameters, b.parameters);
  EXPECT_EQ(a.keyframe_sequence, b.keyframe_sequence);
  EXPECT_EQ(a.exit_keyframes, b.exit_keyframes);
  ASSERT_EQ(a.examples.size(), b.examples.size());
  for (size_t i = 0; i < a.examples.size(); ++i) {
    const Example &x = a.examples[i], &y = b.examples[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.parameters, y.parameters);
    ASSERT_EQ(x.keyframes.size(), y.keyframes.size());
    for (size_t k = 0; k < x.keyframes.size(); ++k) {
      EXPECT_EQ(x.keyframes[k].kind, y.keyframes[k].kind);
      EXPECT_EQ(x.keyframes[k].time, y.keyframes[k].time);
    }
    ASSERT_EQ(x.contacts.size(), y.contacts.size());
    for (size_t k = 0; k < x.contacts.size(); ++k) {
      EXPECT_EQ(x.contacts[k].foot, y.contacts[k].foot);
      EXPECT_EQ(x.contacts[k].start, y.contacts[k].start);
      EXPECT_EQ(x.contacts[k].end, y.contacts[k].end);
    }
    expect_equal(x.motion, y.motion);
  }
  const BlendBasis &p = a.basis, &q = b.basis;
  EXPECT_EQ(p.dims, q.dims);
  EXPECT_EQ(p.examples, q.examples);
  EXPECT_EQ(p.offset, q.offset);
  EXPECT_EQ(p.scale, q.scale);
  EXPECT_EQ(p.points, q.points);
  EXPECT_EQ(p.radius, q.radius);
  EXPECT_EQ(p.linear, q.linear);
  EXPECT_EQ(p.radial, q.radial);
}

void expect_equal(const MotionSet& a, const MotionSet& b) {
  EXPECT_EQ(a.skeleton.names, b.skeleton.names);
  EXPECT_EQ(a.skeleton.parents, b.skeleton.parents);
  EXPECT_EQ(a.skeleton.rest_offsets, b.skeleton.rest_offsets);
  EXPECT_EQ(a.pelvis, b.pelvis);
  EXPECT_EQ(a.facing_in_pelvis, b.facing_in_pelvis);
  for (int f = 0; f < 2; ++f) {
    EXPECT_EQ(a.legs[f].hip, b.legs[f].hip);
    EXPECT_EQ(a.legs[f].knee, b.legs[f].knee);
    EXPECT_EQ(a.legs[f].ankle, b.legs[f].ankle);
    EXPECT_EQ(a.legs[f].toe, b.legs[f].toe);
  }
  ASSERT_EQ(a.modules.size(), b.modules.size());
  for (size_t m = 0; m < a.modules.size(); ++m) expect_equal(a.modules[m], b.modules[m]);
  const InterfaceConfig &c = a.config, &d = b.config;
  EXPECT_EQ(c.filter_alpha, d.filter_alpha);
  EXPECT_EQ(c.responsive_alpha, d.responsive_alpha);
  EXPECT_EQ(c.speed_gain, d.speed_gain);
  EXPECT_EQ(c.move_threshold, d.move_threshold);
  EXPECT_EQ(c.jump_threshold, d.jump_threshold);
  EXPECT_EQ(c.jump_gain, d.jump_gain);
  EXPECT_EQ(c.duck_gain, d.duck_gain);
  EXPECT_EQ(c.tilt_gain, d.tilt_gain);
  EXPECT_EQ(c.turn_angle_threshold, d.turn_angle_threshold);
  EXPECT_EQ(a.provenance.source_hash, b.provenance.source_hash);
  EXPECT_EQ(a.provenance.build_time, b.provenance.build_time);
  EXPECT_EQ(a.provenance.tool_version, b.provenance.tool_version);
  EXPECT_EQ(a.provenance.set_name, b.provenance.set_name);
}

// Little-endian field access, as in PACKAGE_FORMAT.md.
uint64_t get_u64(const std::vector<uint8_t>& b, size_t at) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = v << 8 | b[at + i];
  return v;
}
void put_u64(std::vector<uint8_t>& b, size_t at, uint64_t v) {
  for (int i = 0; i < 8; ++i) b[at + i] = uint8_t(v >> (8 * i));
}
void put_u32(std::vector<uint8_t>& b, size_t at, uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + i] = uint8_t(v >> (8 * i));
}
// Fixes the size and checksum so that only the reader's own checks can refuse.
void reseal(std::vector<uint8_t>& b) {
  put_u64(b, 16, b.size());
  put_u64(b, kPackageChecksumOffset, package_checksum(b.data(), b.size()));
}
struct SectionSpan {
  size_t entry, offset, size;
};
SectionSpan find_section(const std::vector<uint8_t>& b, PackageSection id) {
  const uint32_t count = uint32_t(get_u64(b, 12));
  for (uint32_t i = 0; i < count; ++i) {
    const size_t e = kPackageHeaderSize + i * kPackageSectionEntrySize;
    if ((get_u64(b, e) & 0xffffffffu) == uint32_t(id))
      return {e, size_t(get_u64(b, e + 8)), size_t(get_u64(b, e + 16))};
  }
  ADD_FAILURE() << "no section " << uint32_t(id);
  return {};
}

PackageLoadResult load(const std::vector<uint8_t>& b) {
  return load_package(b.data(), b.size());
}

TEST(Package, RoundTripsEveryField) {
  const MotionSet set = small_set();
  const std::vector<uint8_t> bytes = write_package(set);
  const PackageLoadResult loaded = load(bytes);
  ASSERT_TRUE(loaded) << loaded.error;
  EXPECT_TRUE(loaded.error.empty());
  expect_equal(set, *loaded.set);
  EXPECT_EQ(write_package(*loaded.set), bytes);
}

TEST(Package, WritingIsDeterministic) {
  EXPECT_EQ(write_package(small_set()), write_package(small_set()));
}

TEST(Package, SavesAndLoadsAFile) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("package_test_" + std::to_string(::getpid()) + ".pmpkg"))
                               .string();
  const MotionSet set = small_set();
  save_package(set, path);
  const PackageLoadResult loaded = load_package_file(path);
  std::filesystem::remove(path);
  ASSERT_TRUE(loaded) << loaded.error;
  expect_equal(set, *loaded.set);
  const PackageLoadResult missing = load_package_file(path);
  EXPECT_FALSE(missing);
  EXPECT_NE(missing.error.find(path), std::string::npos) << missing.error;
}

// A path in the temporary folder, unique to this process.
std::string temporary_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("package_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// load_package_file(path) through the C API, given `seconds` to answer: a
// load still blocked then is released by a writer opening and closing the
// FIFO at `path`, and the test fails. The status and the message.
std::pair<pm_status, std::string> load_within(const std::string& path, int seconds) {
  std::future<std::pair<pm_status, std::string>> load = std::async(std::launch::async, [path] {
    pm_package* package = nullptr;
    char error[512] = "";
    const pm_status status = pm_package_load(path.c_str(), &package, error, sizeof error);
    pm_package_free(package);
    return std::pair{status, std::string(error)};
  });
  if (load.wait_for(std::chrono::seconds(seconds)) != std::future_status::ready) {
    ADD_FAILURE() << path << ": no answer within " << seconds << " s";
    ::close(::open(path.c_str(), O_WRONLY | O_NONBLOCK));
  }
  return load.get();
}

TEST(Package, RefusesAFifoWithoutBlocking) {
  const std::string path = temporary_path("fifo.pmpkg");
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  const auto [status, error] = load_within(path, 10);
  std::filesystem::remove(path);
  EXPECT_EQ(status, PM_LOAD_FAILED);
  EXPECT_EQ(error, path + ": not a regular file");
}

TEST(Package, RefusesAFileOverTheInputLimitBeforeReadingIt) {
  const std::string path = temporary_path("huge.pmpkg");
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::ftruncate(fd, off_t(kMaxInputBytes) + 1), 0);  // sparse: no disk used
  ::close(fd);
  const auto [status, error] = load_within(path, 10);
  const PackageLoadResult loaded = load_package_file(path);
  std::filesystem::remove(path);
  EXPECT_EQ(status, PM_LOAD_FAILED);
  EXPECT_EQ(error, path + ": larger than 1 GiB: refused");
  EXPECT_EQ(loaded.error, error);
}

TEST(Package, RefusesEveryTruncation) {
  const std::vector<uint8_t> bytes = write_package(small_set());
  for (size_t n = 0; n < bytes.size(); ++n) {
    const PackageLoadResult r = load_package(bytes.data(), n);
    ASSERT_FALSE(r) << n;
    ASSERT_FALSE(r.error.empty()) << n;
    ASSERT_EQ(r.error.find('\n'), std::string::npos);
  }
}

// A truncation with a fixed-up header reaches the section table checks.
TEST(Package, RefusesEveryResealedTruncation) {
  const std::vector<uint8_t> bytes = write_package(small_set());
  for (size_t n = kPackageHeaderSize; n < bytes.size(); ++n) {
    std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + n);
    reseal(cut);
    const PackageLoadResult r = load(cut);
    ASSERT_FALSE(r) << n;
    ASSERT_FALSE(r.error.empty()) << n;
  }
}

// Shortening one section by any amount makes some read inside it overrun:
// every bounds check of every section reader is exercised.
TEST(Package, RefusesEveryShortenedSection) {
  const std::vector<uint8_t> bytes = write_package(small_set());
  for (uint32_t id = 1; id <= 7; ++id) {
    const SectionSpan s = find_section(bytes, PackageSection(id));
    for (size_t n = 0; n < s.size; ++n) {
      std::vector<uint8_t> b = bytes;
      put_u64(b, s.entry + 16, n);
      reseal(b);
      const PackageLoadResult r = load(b);
      ASSERT_FALSE(r) << "section " << id << " cut to " << n;
      ASSERT_NE(r.error.find("section '"), std::string::npos) << r.error;
    }
  }
}

TEST(Package, ChecksumRejectsBitFlips) {
  const std::vector<uint8_t> bytes = write_package(small_set());
  std::mt19937 rng(20240611);
  std::uniform_int_distribution<size_t> byte(0, bytes.size() - 1);
  for (int i = 0; i < 2000; ++i) {
    std::vector<uint8_t> b = bytes;
    b[byte(rng)] ^= uint8_t(1u << (rng() % 8));
    const PackageLoadResult r = load(b);
    ASSERT_FALSE(r) << i;
    ASSERT_FALSE(r.error.empty());
  }
}

// With the checksum recomputed, flips reach the parser: whatever loads must
// still be sane (the sanitizer build checks that nothing reads out of bounds).
TEST(Package, ResealedBitFlipsNeverCrash) {
  const std::vector<uint8_t> bytes = write_package(small_set());
  std::mt19937 rng(7);
  std::uniform_int_distribution<size_t> byte(0, bytes.size() - 1);
  int refused = 0;
  for (int i = 0; i < 2000; ++i) {
    std::vector<uint8_t> b = bytes;
    b[byte(rng)] ^= uint8_t(1u << (rng() % 8));
    reseal(b);
    const PackageLoadResult r = load(b);
    if (!r) {
      ++refused;
      ASSERT_FALSE(r.error.empty());
      continue;
    }
    for (const Module& m : r.set->modules) {
      ASSERT_EQ(m.basis.examples, int(m.examples.size()));
      for (const Example& e : m.examples)
        ASSERT_EQ(e.motion.rotations.size(), size_t(e.motion.frame_count) * 5);
    }
  }
  EXPECT_GT(refused, 0);
}

TEST(Package, RefusesHugeCountsWithValidChecksum) {
  const std::vector<uint8_t> bytes = write_package(small_set());
  std::vector<uint8_t> b = bytes;
  put_u32(b, find_section(b, PackageSection::skeleton).offset, 0xfffffff0u);
  reseal(b);
  PackageLoadResult r = load(b);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error.find("joints"), std::string::npos) << r.error;

  b = bytes;
  put_u32(b, find_section(b, PackageSection::modules).offset, 0x7fffffffu);
  reseal(b);
  r = load(b);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error.find("modules"), std::string::npos) << r.error;
}

TEST(Package, RefusesBadSemantics) {
  MotionSet set = small_set();
  set.modules[0].basis = fit_blend_basis({{1}, {2}});  // 2 examples' basis for 3 examples
  EXPECT_THROW(write_package(set), std::invalid_argument);

  const std::vector<uint8_t> bytes = write_package(small_set());
  std::vector<uint8_t> b = bytes;
  // Joint 1's parent: after the joint count (4), joint 0 (name 4 + 4, parent 4,
  // offset 12) and joint 1's name (4 + 5).
  put_u32(b, find_section(b, PackageSection::skeleton).offset + 4 + 24 + 9, 3);
  reseal(b);
  PackageLoadResult r = load(b);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error.find("parent 3"), std::string::npos) << r.error;

  b = bytes;
  b[find_section(b, PackageSection::modules).offset + 4] = kModuleKindCount;
  reseal(b);
  r = load(b);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error.find("module kind"), std::string::npos) << r.error;

  b = bytes;
  b[8] = 2;  // format version
  reseal(b);
  r = load(b);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error.find("format version 2"), std::string::npos) << r.error;
}

// The first place `value`'s bytes stand in section `id`.
size_t find_bytes(const std::vector<uint8_t>& b, PackageSection id, const void* value, size_t n) {
  const SectionSpan s = find_section(b, id);
  const auto* v = static_cast<const uint8_t*>(value);
  const auto at = std::search(b.begin() + s.offset, b.begin() + s.offset + s.size, v, v + n);
  EXPECT_NE(at, b.begin() + s.offset + s.size);
  return at - b.begin();
}

// Frame times and config values the engine would divide by or filter with
// are bounded: a package outside them, checksum valid, is refused at load,
// and export refuses to write one.
TEST(Package, RefusesFrameTimesAndConfigOutsideTheirRanges) {
  MotionSet set = small_set();
  set.modules[0].examples[0].motion.frame_time = 1e-300;
  EXPECT_THROW(write_package(set), std::invalid_argument);

  const std::vector<uint8_t> bytes = write_package(small_set());
  const double frame_time = small_set().modules[0].examples[0].motion.frame_time;
  for (const double bad : {1e-300, 0.0, 20.0, std::nan("")}) {
    std::vector<uint8_t> b = bytes;
    std::memcpy(&b[find_bytes(b, PackageSection::modules, &frame_time, 8)], &bad, 8);
    reseal(b);
    const PackageLoadResult r = load(b);
    ASSERT_FALSE(r) << bad;
    EXPECT_NE(r.error.find("frame time of '"), std::string::npos) << r.error;
  }
  const float speed_gain = small_set().config.speed_gain;
  for (const float bad : {1e30f, -1.0f, std::nanf("")}) {
    std::vector<uint8_t> b = bytes;
    std::memcpy(&b[find_bytes(b, PackageSection::config, &speed_gain, 4)], &bad, 4);
    reseal(b);
    const PackageLoadResult r = load(b);
    ASSERT_FALSE(r) << bad;
    EXPECT_NE(r.error.find("speed_gain: "), std::string::npos) << r.error;
    EXPECT_NE(r.error.find(" is outside 0 to 1"), std::string::npos) << r.error;
  }
}

void expect_same_tracks(const BlendTracks& a, const BlendTracks& b) {
  ASSERT_EQ(a.reference.size(), b.reference.size());
  for (size_t j = 0; j < a.reference.size(); ++j)
    EXPECT_EQ(a.reference[j].coeffs(), b.reference[j].coeffs());
  EXPECT_EQ(a.layout, b.layout);
  EXPECT_EQ(a.rows, b.rows);
  ASSERT_EQ(a.roots.size(), b.roots.size());
  for (size_t i = 0; i < a.roots.size(); ++i) {
    ASSERT_EQ(a.roots[i].size(), b.roots[i].size());
    for (size_t f = 0; f < a.roots[i].size(); ++f) {
      const RootSample &x = a.roots[i][f], &y = b.roots[i][f];
      EXPECT_EQ(x.frame.ground_position, y.frame.ground_position);
      EXPECT_EQ(x.frame.yaw, y.frame.yaw);
      EXPECT_EQ(x.facing, y.facing);
      EXPECT_EQ(x.pelvis_rotation.coeffs(), y.pelvis_rotation.coeffs());
      EXPECT_EQ(x.pelvis_offset, y.pelvis_offset);
    }
  }
}

// The blend tracks a package carries are exactly what the runtime would
// compute from its examples; a package without them (written before the
// section existed: its id unknown here) loads with them computed.
TEST(Package, CarriesTheBlendTracksItsExamplesGive) {
  const std::vector<uint8_t> bytes = write_package(small_set());
  const PackageLoadResult stored = load(bytes);
  ASSERT_TRUE(stored) << stored.error;
  for (const Module& m : stored.set->modules) {
    ASSERT_FALSE(m.blend_tracks.reference.empty());
    expect_same_tracks(m.blend_tracks, make_blend_tracks(*stored.set, m));
  }
  std::vector<uint8_t> older = bytes;
  put_u32(older, find_section(older, PackageSection::blend_tracks).entry, 99);
  reseal(older);
  const PackageLoadResult computed = load(older);
  ASSERT_TRUE(computed) << computed.error;
  for (size_t m = 0; m < computed.set->modules.size(); ++m)
    expect_same_tracks(computed.set->modules[m].blend_tracks, stored.set->modules[m].blend_tracks);
}

TEST(Package, RefusesBrokenBlendTracks) {
  const std::vector<uint8_t> bytes = write_package(small_set());
  const MotionSet set = small_set();
  const SectionSpan s = find_section(bytes, PackageSection::blend_tracks);
  // The first module's first tangent follows the count, its references, its
  // moving translation joints and its fixed translations.
  const size_t moving = make_blend_tracks(set, set.modules.front()).moving_translations.size();
  const size_t tangent = s.offset + 4 + 16 * set.skeleton.joint_count() + 4 + 8 * moving +
                         12 * set.skeleton.joint_count();
  std::vector<uint8_t> b = bytes;
  put_u32(b, tangent, std::bit_cast<uint32_t>(NAN));
  reseal(b);
  PackageLoadResult r = load(b);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error.find("section 'blend_tracks'"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("tangents are not finite"), std::string::npos) << r.error;
  // Its first root sample's facing (after the example's tangents), doubled.
  const Clip& clip = set.modules.front().examples.front().motion;
  const size_t facing = tangent + 12 * clip.rotations.size() + 3 * 4;
  b = bytes;
  put_u32(b, facing, std::bit_cast<uint32_t>(2.0f));
  reseal(b);
  r = load(b);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error.find("not of unit length"), std::string::npos) << r.error;
}

TEST(Package, RefusesNonUnitRotations) {
  MotionSet set = small_set();
  set.modules[1].examples[2].motion.rotations[7].coeffs() *= 2;
  EXPECT_THROW(write_package(set), std::invalid_argument);
  set.modules[1].examples[2].motion.rotations[7].coeffs().setConstant(NAN);
  EXPECT_THROW(write_package(set), std::invalid_argument);
}

// Found by fuzz_package: finite but absurd positions (1e34 m) loaded, and
// the engine's products of them overflowed into non-finite joint transforms.
TEST(Package, RefusesAbsurdPositionsAndScales) {
  MotionSet set = small_set();
  set.modules[1].examples[2].motion.translations[7].x() = 1e34f;
  try {
    write_package(set);
    ADD_FAILURE() << "a translation of 1e34 m was written";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("translations are not finite or beyond"),
              std::string::npos)
        << e.what();
  }
  set = small_set();
  set.modules[1].examples[1].motion.scales[3].y() = 1e6f;
  EXPECT_THROW(write_package(set), std::invalid_argument);
  set = small_set();
  set.skeleton.rest_offsets[2].z() = -2e4f;
  for (Module& m : set.modules)
    for (Example& e : m.examples) e.motion.skeleton = set.skeleton;
  EXPECT_THROW(write_package(set), std::invalid_argument);
}

// What the engine indexes with or divides by, just past its bound or
// inconsistent (the second adversarial pass, S7): the writer checks by
// loading, so each is refused by the loader.
// Names under the importers' rule: a joint named "Sp\nne" loaded, and `run -o`
// then wrote a BVH that `inspect` refused.
TEST(Package, RefusesNamesTheImportersRefuse) {
  const struct {
    PackageSection section;
    const char* name;
    size_t at;
    char byte;
    const char* part;
  } cases[] = {
      {PackageSection::skeleton, "Spine", 2, '\n', "joint name has a control character"},
      {PackageSection::modules, "jump0", 3, '\xff', "example name is not valid UTF-8"},
      {PackageSection::modules, "jump0_clip", 8, '\a', "clip name has a control character"},
      {PackageSection::provenance, "test set", 4, '\x1b', "set name has a control character"},
  };
  const std::vector<uint8_t> bytes = write_package(small_set());
  for (const auto& [section, name, at, byte, part] : cases) {
    SCOPED_TRACE(part);
    std::vector<uint8_t> b = bytes;
    b[find_bytes(b, section, name, std::strlen(name)) + at] = uint8_t(byte);
    reseal(b);
    const PackageLoadResult r = load(b);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error.find(part), std::string::npos) << r.error;
  }
}

// The message write_package refuses `set` with (it checks by loading), or "".
std::string write_refusal(const MotionSet& set) {
  try {
    write_package(set);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// Adversarial pass 5 C7: two joints of one name loaded and ran, and a
// root_parent scaling by 1e4 made `run -o` write translations of 9e12 m.
TEST(Package, RefusesDuplicateJointNamesAndARootParentBeyondTheBounds) {
  MotionSet set = small_set();
  set.skeleton.names[4] = "LeftLeg";
  for (Module& m : set.modules)
    for (Example& e : m.examples) e.motion.skeleton = set.skeleton;
  EXPECT_NE(write_refusal(set).find("duplicate joint name 'LeftLeg'"), std::string::npos)
      << write_refusal(set);

  set = small_set();
  set.modules[1].examples[1].motion.root_parent.linear() *= 1e4f;
  EXPECT_NE(write_refusal(set).find("root_parent is not a rotation and a translation"),
            std::string::npos)
      << write_refusal(set);

  set = small_set();
  Clip& far = set.modules[1].examples[1].motion;
  far.root_parent = Eigen::Translation3f(9000, 0, 0);
  far.translations[0].x() = 9000;  // frame 0, the root: 18 km away
  EXPECT_NE(write_refusal(set).find("root_parent puts the root beyond ±10000 m"), std::string::npos)
      << write_refusal(set);
  far.translations[0].x() = 900;
  EXPECT_EQ(write_refusal(set), "");
}

TEST(Package, RefusesInconsistentRigsAndValuesJustPastTheirBounds) {
  const struct {
    std::function<void(MotionSet&)> change;
    const char* part;
  } cases[] = {
      {[](MotionSet& s) { s.legs[1] = s.legs[0]; }, "joint 3 has two roles in the rig"},
      {[](MotionSet& s) { s.pelvis = 4; }, "joint 4 has two roles in the rig"},
      {[](MotionSet& s) {
         s.legs[0] = {2, 1, -1, -1};
       },
       "leg joint 1 lies above joint 2, the one before it"},
      {[](MotionSet& s) { s.modules[0].basis.scale[0] = 1e-38f; }, "neither 0 nor at least"},
      {[](MotionSet& s) { s.modules[0].basis.scale[0] = 0; }, "a point is not 0"},
      {[](MotionSet& s) {
         Example& e = s.modules[1].examples[0];
         e.contacts[1].end = float(e.motion.frame_count * e.motion.frame_time);
       },
       "a contact of 'jump0' lies outside its clip"},
      {[](MotionSet& s) { s.modules[0].examples[0].parameters[0] = -10000.001f; },
       "a parameter is not finite or beyond ±10000"},
  };
  for (const auto& [change, part] : cases) {
    SCOPED_TRACE(part);
    MotionSet set = small_set();
    change(set);
    try {
      write_package(set);
      ADD_FAILURE() << "written";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  }
}

// ---- Blend weights ----

// The basis evaluated in double from its stored coefficients: checks the fit
// itself, separately from float evaluation.
std::vector<double> weights_in_double(const BlendBasis& b, const std::vector<float>& p) {
  std::vector<double> q(b.dims), w(b.examples);
  for (int k = 0; k < b.dims; ++k) q[k] = (double(p[k]) - b.offset[k]) * b.scale[k];
  for (int i = 0; i < b.examples; ++i) {
    double v = b.linear[b.dims * b.examples + i];
    for (int k = 0; k < b.dims; ++k) v += b.linear[k * b.examples + i] * q[k];
    for (int j = 0; j < b.examples; ++j) {
      double d2 = 0;
      for (int k = 0; k < b.dims; ++k) d2 += std::pow(q[k] - b.points[k * b.examples + j], 2);
      v += b.radial[j * b.examples + i] * cubic_bspline(std::sqrt(d2) / b.radius[j]);
    }
    w[i] = v;
  }
  return w;
}

std::vector<std::vector<float>> scattered_2d() {
  return {{0.5f, 10}, {1.5f, 12}, {1.0f, 30}, {3.0f, 5}, {2.2f, 25}, {2.8f, 40}, {0.7f, 45}};
}

// Two straight walks whose angles differ by float noise (1e-7 degrees) do
// not vary in angle: the fit gives it scale 0 (the posture layer's mark, a
// package's bound), not 1e7.
TEST(BlendWeights, FloatNoiseIsNoVariation) {
  const BlendBasis b = fit_blend_basis({{-5.3e-8f, 1.2f}, {-1.46e-7f, 2.5f}});
  EXPECT_EQ(b.scale[0], 0.0f);
  EXPECT_NEAR(b.scale[1], 1 / 1.3f, 1e-6f);
}

TEST(BlendWeights, ReproduceEachExampleExactly) {
  const auto params = scattered_2d();
  const BlendBasis basis = fit_blend_basis(params);
  std::vector<float> w(params.size());
  for (size_t i = 0; i < params.size(); ++i) {
    const std::vector<double> wd = weights_in_double(basis, params[i]);
    blend_weights_unclamped(basis, params[i].data(), w.data());
    for (size_t j = 0; j < params.size(); ++j) {
      EXPECT_NEAR(wd[j], i == j ? 1.0 : 0.0, 1e-6) << i << " " << j;
      EXPECT_NEAR(w[j], i == j ? 1.0f : 0.0f, 1e-5f) << i << " " << j;
    }
    blend_weights(basis, params[i].data(), w.data());
    for (size_t j = 0; j < params.size(); ++j) EXPECT_NEAR(w[j], i == j ? 1.0f : 0.0f, 1e-5f);
  }
}

// Examples span speed [0.5, 3] and angle [5, 45]; the margin adds a quarter
// of that range on each side.
bool beyond_margin(const float* p) {
  return p[0] < 0.5f - 0.625f || p[0] > 3 + 0.625f || p[1] < 5 - 10 || p[1] > 45 + 10;
}

TEST(BlendWeights, PartitionOfUnity) {
  const BlendBasis basis = fit_blend_basis(scattered_2d());
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> speed(-2, 6), angle(-30, 80);
  std::vector<float> w(basis.examples);
  int beyond = 0;
  for (int i = 0; i < 1000; ++i) {
    const float p[2] = {speed(rng), angle(rng)};
    blend_weights_unclamped(basis, p, w.data());
    EXPECT_NEAR(std::accumulate(w.begin(), w.end(), 0.0f), 1.0f, 1e-4f);
    blend_weights(basis, p, w.data());
    EXPECT_NEAR(std::accumulate(w.begin(), w.end(), 0.0f), 1.0f, 1e-5f);
    for (float x : w) EXPECT_LT(std::abs(x), 2.0f);
    if (!beyond_margin(p)) continue;
    ++beyond;
    for (float x : w) EXPECT_GE(x, 0.0f);
  }
  EXPECT_GT(beyond, 100);
}

TEST(BlendWeights, ContinuousAcrossTheExamplesBox) {
  const BlendBasis basis = fit_blend_basis(scattered_2d());
  std::vector<float> a(basis.examples), b(basis.examples);
  for (float speed = 2.0f; speed < 4.0f; speed += 0.01f) {
    const float p[2] = {speed, 20}, q[2] = {speed + 0.001f, 20};
    blend_weights(basis, p, a.data());
    blend_weights(basis, q, b.data());
    for (int i = 0; i < basis.examples; ++i) ASSERT_NEAR(a[i], b[i], 0.01f) << speed;
  }
}

TEST(BlendWeights, ReproduceLinearFunctionsInsideTheBox) {
  const auto params = scattered_2d();
  const BlendBasis basis = fit_blend_basis(params);
  std::vector<float> w(basis.examples);
  for (float speed : {0.6f, 1.7f, 2.9f})
    for (float angle : {6.0f, 21.0f, 44.0f}) {
      const float p[2] = {speed, angle};
      blend_weights(basis, p, w.data());
      float s = 0, a = 0;
      for (int i = 0; i < basis.examples; ++i) s += w[i] * params[i][0], a += w[i] * params[i][1];
      EXPECT_NEAR(s, speed, 1e-4f);
      EXPECT_NEAR(a, angle, 1e-3f);
    }
}

TEST(BlendWeights, BoundedOutsideTheHull) {
  const BlendBasis basis = fit_blend_basis(scattered_2d());
  std::vector<float> far(basis.examples), edge(basis.examples), raw(basis.examples);
  const float way_out[2] = {1e6f, -1e6f};
  // The box edge: range [0.5, 3] and [5, 45] extended by a quarter each way.
  const float box_edge[2] = {3.0f + 0.25f * 2.5f, 5.0f - 0.25f * 40};
  blend_weights(basis, way_out, far.data());
  blend_weights(basis, box_edge, edge.data());
  blend_weights_unclamped(basis, way_out, raw.data());
  float largest_raw = 0;
  for (int i = 0; i < basis.examples; ++i) {
    EXPECT_GE(far[i], 0.0f);
    EXPECT_LE(far[i], 1.0f);
    EXPECT_NEAR(far[i], edge[i], 1e-6f);
    largest_raw = std::max(largest_raw, std::abs(raw[i]));
  }
  EXPECT_GT(largest_raw, 1000.0f);  // what clamping saves the pose from
}

TEST(BlendWeights, OneExampleWeighsOne) {
  const BlendBasis basis = fit_blend_basis({{1.0f, 2.0f}});
  float w = 0;
  for (float x : {-100.0f, 1.0f, 7.0f}) {
    const float p[2] = {x, -x};
    blend_weights(basis, p, &w);
    EXPECT_FLOAT_EQ(w, 1.0f);
    blend_weights_unclamped(basis, p, &w);
    EXPECT_FLOAT_EQ(w, 1.0f);
  }
}

TEST(BlendWeights, IgnoresADimensionWithoutVariation) {
  const BlendBasis basis = fit_blend_basis({{0, 5}, {1, 5}, {3, 5}});
  EXPECT_EQ(basis.scale[1], 0.0f);
  std::vector<float> a(3), b(3);
  const float p[2] = {2, 5}, q[2] = {2, -40};
  blend_weights(basis, p, a.data());
  blend_weights(basis, q, b.data());
  EXPECT_EQ(a, b);
}

// Bandai's old-style walk, run and dash (speed, turning, tilt, bend, duck):
// each leans and ducks as its speed goes, none by intent. The engine asks a
// walk for posture 0 and leaves the lean to the posture layer; with those
// dimensions in the basis, a walk asked for the dash's speed and turning
// blended half the walk.
TEST(BlendWeights, ModuleBasisLeavesOutPostureThatFollowsTheGait) {
  const std::vector<std::vector<float>> examples{{0.569f, -1.105f, 7.621f, 22.777f, 0.043f},
                                                 {2.044f, -0.543f, 14.360f, 17.617f, 0.057f},
                                                 {3.553f, 3.862f, -3.358f, 27.913f, 0.063f}};
  const BlendBasis basis = fit_module_basis(ModuleKind::locomotion, examples);
  EXPECT_EQ(basis.scale[2], 0.0f);  // tilt spreads 17.7 degrees, all of it with speed and turning
  EXPECT_EQ(basis.scale[3], 0.0f);
  EXPECT_EQ(basis.scale[4], 0.0f);
  for (size_t e = 0; e < examples.size(); ++e) {
    const float upright[5] = {examples[e][0], examples[e][1], 0, 0, 0};
    std::vector<float> w(examples.size());
    blend_weights(basis, upright, w.data());
    for (size_t i = 0; i < w.size(); ++i) EXPECT_NEAR(w[i], i == e ? 1.0f : 0.0f, 1e-4f) << e;
  }
  // Standing's posture is the layer's always, and its basis is left as it is.
  EXPECT_NE(fit_module_basis(ModuleKind::standing, {{0, 0, 0}, {20, 0, 0}}).scale[0], 0.0f);
}

// A lean the examples choose, apart from their speed (walks leaning 20
// degrees either way at one speed), stays in the basis; 5 degrees of lean
// about a line through speed does not.
TEST(BlendWeights, ModuleBasisKeepsPostureTheExamplesChoose) {
  const BlendBasis chosen = fit_module_basis(
      ModuleKind::locomotion,
      {{1, 0, 0, 0, 0}, {2, 0, 0, 0, 0}, {1, 20, 0, 0, 0}, {1, 0, 20, 0, 0}, {1, 0, -20, 0, 0}});
  EXPECT_NE(chosen.scale[2], 0.0f);
  std::vector<std::vector<float>> by_the_way;
  for (int i = 0; i < 8; ++i) {
    const float speed = 0.5f + 0.4f * i;
    by_the_way.push_back({speed, 0, 8 * speed + (i % 2 ? 2.5f : -2.5f), 0, 0.01f * i});
  }
  const BlendBasis incidental = fit_module_basis(ModuleKind::locomotion, by_the_way);
  EXPECT_EQ(incidental.scale[2], 0.0f);  // 26 degrees overall, 5 apart from the speed
  EXPECT_EQ(incidental.scale[4], 0.0f);  // 7 cm overall, all of it with the speed
  EXPECT_NE(incidental.scale[0], 0.0f);
}

TEST(BlendWeights, RefusesDuplicateParameters) {
  try {
    fit_blend_basis({{0, 1}, {2, 3}, {4, 5}, {2, 3}});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("examples 1 and 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fit_blend_basis({}), std::invalid_argument);
  EXPECT_THROW(fit_blend_basis({{0, 1}, {2}}), std::invalid_argument);
}

// ---- Leave-one-out ----

Module linear_module(const std::vector<float>& params) {
  using K = KeyframeKind;
  return make_module(ModuleKind::turn_left, five_joints(), params,
                     {K::right_down, K::left_down, K::right_down});
}

TEST(LeaveOneOut, LinearExamplesPredictTheMiddleExactly) {
  const std::vector<double> errors = leave_one_out_errors(linear_module({0, 1, 2}), five_joints());
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_LT(errors[1], 1e-5);
  // The ends are predicted by clamped extrapolation: the nearest example.
  EXPECT_GT(errors[0], 1e-3);
  EXPECT_GT(errors[2], 1e-3);
}

TEST(LeaveOneOut, AnOutlierRaisesTheError) {
  Module m = linear_module({0, 1, 2, 3, 4});
  const std::vector<double> clean = leave_one_out_errors(m, five_joints());
  m.examples[2] = linear_example("outlier", five_joints(), 2, m.keyframe_sequence, 0.4f);
  const std::vector<double> noisy = leave_one_out_errors(m, five_joints());
  for (int i = 1; i <= 3; ++i) EXPECT_LT(clean[i], 1e-5) << i;
  EXPECT_GT(noisy[2], 0.03);
  EXPECT_GT(noisy[1], 0.005);
  EXPECT_GT(noisy[3], 0.005);
}

TEST(LeaveOneOut, FewerThanThreeExamplesGiveNaN) {
  const std::vector<double> errors = leave_one_out_errors(linear_module({0, 1}), five_joints());
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_TRUE(std::isnan(errors[0]) && std::isnan(errors[1]));
}

}  // namespace
}  // namespace penmime
