#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <new>
#include <string_view>
#include <unordered_set>
#include <vector>

#include "penmime/blend_weights.h"
#include "penmime/input_file.h"
#include "penmime/input_limits.h"
#include "penmime/name_rules.h"
#include "penmime/package.h"
#include "penmime/pose_blend.h"

namespace penmime {
namespace {

// Sane magnitudes (kMaxDistance and kMaxScale of input_limits.h for positions
// and scales): a package beyond them is corrupt, and within them the engine's
// products of positions and scales stay finite. Parameters, basis coefficients and radii: fitted
// ones stay far below, and sums of a hundred products of them stay finite.
constexpr float kMaxCoefficient = 1e6f;

// Thrown inside the reader only; load_package turns it into the result's error.
struct PackageError {
  std::string message;
};

// Names come from the file: control characters would break the one-line error.
[[noreturn]] void fail(std::string what) {
  for (char& c : what)
    if (static_cast<unsigned char>(c) < 0x20) c = '?';
  throw PackageError{"package: " + what};
}

std::string_view section_name(uint32_t id) {
  switch (static_cast<PackageSection>(id)) {
    case PackageSection::provenance:
      return "provenance";
    case PackageSection::skeleton:
      return "skeleton";
    case PackageSection::rig:
      return "rig";
    case PackageSection::modules:
      return "modules";
    case PackageSection::bases:
      return "bases";
    case PackageSection::config:
      return "config";
    case PackageSection::blend_tracks:
      return "blend_tracks";
  }
  return "unknown";
}

uint32_t load_u32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
uint64_t load_u64(const uint8_t* p) {
  return load_u32(p) | uint64_t(load_u32(p + 4)) << 32;
}

// Bounds-checked little-endian reads over one section [begin, end) of the file.
class Reader {
 public:
  Reader(const uint8_t* file, size_t begin, size_t end, std::string_view section)
      : file_(file), pos_(begin), end_(end), section_(section) {}

  [[noreturn]] void fail_here(const std::string& what) const {
    fail("section '" + std::string(section_) + "' at offset " + std::to_string(pos_) + ": " + what);
  }

  // Reserves `count` elements of `size` bytes each, refusing what the section cannot hold.
  void need(uint64_t count, size_t size, std::string_view what) const {
    if (size != 0 && count > (end_ - pos_) / size)
      fail_here(std::to_string(count) + " " + std::string(what) + " of " + std::to_string(size) +
                " bytes overrun the section (" + std::to_string(end_ - pos_) + " bytes left)");
  }
  uint32_t count(size_t element_size, std::string_view what) {
    const uint32_t n = u32();
    need(n, element_size, what);
    return n;
  }

  uint8_t u8() { return *take(1); }
  uint32_t u32() { return load_u32(take(4)); }
  int32_t i32() { return static_cast<int32_t>(u32()); }
  uint64_t u64() { return load_u64(take(8)); }
  int64_t i64() { return static_cast<int64_t>(u64()); }
  float f32() { return std::bit_cast<float>(u32()); }
  double f64() { return std::bit_cast<double>(u64()); }
  float bounded_f32(std::string_view what, float limit) {
    const float v = f32();
    if (!(std::abs(v) <= limit))
      fail_here(std::string(what) + " is not finite or beyond ±" + std::to_string(int(limit)));
    return v;
  }
  float finite_f32(std::string_view what) {
    const float v = f32();
    if (!std::isfinite(v)) fail_here(std::string(what) + " is not finite");
    return v;
  }
  std::string string(std::string_view what) {
    const uint32_t n = count(1, what);
    const uint8_t* p = take(n);
    return std::string(reinterpret_cast<const char*>(p), n);
  }
  // A name of a joint, clip, example or set, under the rule the importers and
  // the set reader apply: a control character or invalid UTF-8 reached the
  // BVH that `run -o` writes, which `inspect` then refused.
  std::string name(std::string_view what, bool may_be_empty = false) {
    std::string text = string(std::string(what) + " bytes");
    if (const std::string problem = name_problem(text);
        !problem.empty() && !(may_be_empty && text.empty()))
      fail_here(std::string(what) + " " + problem);
    return text;
  }
  // `n` floats straight into `out` (the caller reserved them with need()).
  void floats(float* out, size_t n) {
    const uint8_t* p = take(n * 4);
    if constexpr (std::endian::native == std::endian::little)
      std::memcpy(out, p, n * 4);
    else
      for (size_t i = 0; i < n; ++i) out[i] = std::bit_cast<float>(load_u32(p + 4 * i));
  }
  void expect_end() const {
    if (pos_ != end_) fail_here(std::to_string(end_ - pos_) + " unread bytes at the end");
  }

 private:
  const uint8_t* take(size_t n) {
    if (n > end_ - pos_)
      fail_here("reading " + std::to_string(n) + " bytes overruns the section (" +
                std::to_string(end_ - pos_) + " bytes left)");
    const uint8_t* p = file_ + pos_;
    pos_ += n;
    return p;
  }

  const uint8_t* file_;
  size_t pos_, end_;
  std::string_view section_;
};

template <typename Enum>
Enum read_enum(Reader& in, int count, std::string_view what) {
  const uint8_t v = in.u8();
  if (v >= count) in.fail_here(std::string(what) + " " + std::to_string(v) + " is out of range");
  return static_cast<Enum>(v);
}

void read_provenance(Reader& in, Provenance& p) {
  p.source_hash = in.u64();
  p.build_time = in.i64();
  p.tool_version = in.string("tool version bytes");
  p.set_name = in.name("set name", true);  // a set without a name (an older one) has none
}

void read_skeleton(Reader& in, Skeleton& s) {
  constexpr size_t kMinJointBytes = 4 + 4 + 12;
  const uint32_t joints = in.count(kMinJointBytes, "joints");
  if (joints == 0) in.fail_here("the skeleton has no joints");
  s.names.resize(joints);
  s.parents.resize(joints);
  s.rest_offsets.resize(joints);
  std::unordered_set<std::string_view> names;  // views of s.names, which is not resized again
  for (uint32_t j = 0; j < joints; ++j) {
    s.names[j] = in.name("joint name");
    // The importers refuse them: a retarget or a BVH written by `run -o` maps joints by name.
    if (!names.insert(s.names[j]).second) in.fail_here("duplicate joint name '" + s.names[j] + "'");
    s.parents[j] = in.i32();
    const bool parent_ok = j == 0 ? s.parents[j] == -1 : s.parents[j] >= 0 && s.parents[j] < int(j);
    if (!parent_ok)
      in.fail_here("joint " + std::to_string(j) + " has parent " + std::to_string(s.parents[j]) +
                   " (parents must precede their children, joint 0 is the only root)");
    for (int k = 0; k < 3; ++k)
      s.rest_offsets[j][k] = in.bounded_f32("a rest offset", kMaxDistance);
  }
}

int read_joint(Reader& in, int joints, bool optional, std::string_view what) {
  const int j = in.i32();
  if (j >= joints || j < (optional ? -1 : 0))
    in.fail_here(std::string(what) + " joint " + std::to_string(j) + " is not a joint of the " +
                 std::to_string(joints) + "-joint skeleton");
  return j;
}

bool lies_below(const Skeleton& s, int joint, int ancestor) {
  for (int j = s.parents[joint]; j >= 0; j = s.parents[j])
    if (j == ancestor) return true;
  return false;
}

// The rig's joints are distinct, and no joint of a leg lies above the one
// before it (hip, knee, ankle, toe; -1 for one it lacks): with a leg given
// twice, a pelvis that is a toe or a knee below its ankle, IK and contacts
// would move the wrong bones. "Not above", not "below": a rig may hang its
// feet off another bone (RobotExpressive's Foot.L is no child of its knee).
void check_rig(const Reader& in, const MotionSet& set) {
  std::vector<int> used{set.pelvis};
  for (const Leg& leg : set.legs) {
    int above = -1;
    for (int j : {leg.hip, leg.knee, leg.ankle, leg.toe}) {
      if (j < 0) continue;
      if (std::find(used.begin(), used.end(), j) != used.end())
        in.fail_here("joint " + std::to_string(j) + " has two roles in the rig");
      if (above >= 0 && lies_below(set.skeleton, above, j))
        in.fail_here("leg joint " + std::to_string(j) + " lies above joint " +
                     std::to_string(above) + ", the one before it");
      used.push_back(j);
      above = j;
    }
  }
}

void read_rig(Reader& in, MotionSet& set) {
  const int joints = set.skeleton.joint_count();
  set.pelvis = read_joint(in, joints, false, "pelvis");
  for (int k = 0; k < 3; ++k) set.facing_in_pelvis[k] = in.finite_f32("facing");
  if (set.facing_in_pelvis.squaredNorm() < 1e-12f) in.fail_here("facing is the zero vector");
  for (Leg& leg : set.legs) {
    leg.hip = read_joint(in, joints, true, "hip");
    leg.knee = read_joint(in, joints, true, "knee");
    leg.ankle = read_joint(in, joints, true, "ankle");
    leg.toe = read_joint(in, joints, true, "toe");
  }
  check_rig(in, set);
}

// The engine takes root_parent as rigid (pose_blend.h's frame_root); a scale
// of 1e4 in it put the root 9e12 m away in the BVH `run -o` wrote.
void read_root_parent(Reader& in, Eigen::Affine3f& m) {
  m.setIdentity();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 3; ++r) m.matrix()(r, c) = in.bounded_f32("root_parent", kMaxDistance);
  const Eigen::Matrix3f r = m.linear();
  const float off_orthonormal =
      (r.transpose() * r - Eigen::Matrix3f::Identity()).cwiseAbs().maxCoeff();
  if (!(off_orthonormal <= 1e-3f && r.determinant() > 0))
    in.fail_here("root_parent is not a rotation and a translation");
}

void read_keyframes(Reader& in, Example& e) {
  e.keyframes.resize(in.count(5, "keyframes"));
  float previous = 0;
  for (Keyframe& k : e.keyframes) {
    k.kind = read_enum<KeyframeKind>(in, kKeyframeKindCount, "keyframe kind");
    k.time = in.finite_f32("keyframe time");
    if (k.time < previous) in.fail_here("keyframe times of '" + e.name + "' decrease");
    previous = k.time;
  }
}

void read_contacts(Reader& in, Example& e) {
  e.contacts.resize(in.count(9, "contacts"));
  for (ContactInterval& c : e.contacts) {
    c.foot = read_enum<Foot>(in, 2, "foot");
    c.start = in.finite_f32("contact start");
    c.end = in.finite_f32("contact end");
    if (c.end < c.start) in.fail_here("a contact of '" + e.name + "' ends before it starts");
  }
}

void read_rotations(Reader& in, std::vector<Eigen::Quaternionf>& out, size_t n) {
  in.need(n, 16, "rotations");
  out.resize(n);
  static_assert(sizeof(Eigen::Quaternionf) == 16);
  in.floats(out.data()->coeffs().data(), 4 * n);  // x, y, z, w: Eigen's storage order
  // One pass without early exit (it vectorises); NaN fails the comparison.
  bool unit = true;
  for (const Eigen::Quaternionf& q : out) unit &= std::abs(q.squaredNorm() - 1.0f) <= 1e-3f;
  if (!unit) in.fail_here("a rotation is not a finite unit quaternion");
}

// |v| <= limit for every value, NaN and infinities excluded: without the sign
// bit, a float's bits order like its magnitude, and NaN and infinities lie
// above every finite one. Integer tests without early exit, so the loop vectorises.
bool all_within(const float* v, size_t n, float limit) {
  const uint32_t max = std::bit_cast<uint32_t>(limit);
  uint32_t bad = 0;
  for (size_t i = 0; i < n; ++i) bad |= (std::bit_cast<uint32_t>(v[i]) & 0x7fffffff) > max;
  return bad == 0;
}

void read_vectors(Reader& in, std::vector<Eigen::Vector3f>& out, size_t n, std::string_view what,
                  float limit) {
  in.need(n, 12, what);
  out.resize(n);
  static_assert(sizeof(Eigen::Vector3f) == 12);
  in.floats(out.data()->data(), 3 * n);
  if (!all_within(out.data()->data(), 3 * n, limit))
    in.fail_here(std::string(what) + " are not finite or beyond ±" + std::to_string(int(limit)));
}

// Where root_parent puts the root stays within the bounds of every position.
void check_root_in_bounds(const Reader& in, const Clip& clip) {
  const size_t joints = size_t(clip.joint_count());
  for (size_t k = 0; k < clip.translations.size(); k += joints) {
    const Eigen::Vector3f root = clip.root_parent * clip.translations[k];
    if (!all_within(root.data(), 3, kMaxDistance))
      in.fail_here("root_parent puts the root beyond ±" + std::to_string(int(kMaxDistance)) + " m");
  }
}

void read_frames(Reader& in, const Skeleton& skeleton, Example& e) {
  Clip& clip = e.motion;
  clip.skeleton = skeleton;
  clip.frame_time = in.f64();
  if (!frame_time_in_range(clip.frame_time))
    in.fail_here("frame time of '" + e.name + "' is outside " + kFrameTimeRange);
  const uint32_t frames = in.u32();
  if (frames == 0) in.fail_here("example '" + e.name + "' has no frames");
  const uint8_t flags = in.u8();
  if (flags > 1) in.fail_here("unknown example flags " + std::to_string(flags));
  read_root_parent(in, clip.root_parent);
  // One check for the whole frame block, before any of it is allocated.
  const size_t per_frame =
      static_cast<size_t>(skeleton.joint_count()) * (16 + 12 + (flags ? 12 : 0));
  in.need(frames, per_frame, "frames");
  clip.frame_count = static_cast<int>(frames);
  const size_t n = static_cast<size_t>(frames) * skeleton.joint_count();
  read_rotations(in, clip.rotations, n);
  read_vectors(in, clip.translations, n, "translations", kMaxDistance);
  check_root_in_bounds(in, clip);
  if (flags) read_vectors(in, clip.scales, n, "scales", kMaxScale);
}

// Keyframes and contacts index the example's frames (the timewarp, the feet):
// they lie in its clip, give or take the half frame a contact may round to.
void check_times_in_clip(const Reader& in, const Example& e) {
  const Clip& clip = e.motion;
  const double end = (clip.frame_count - 0.5) * clip.frame_time;
  const auto outside = [&](float t) { return !(t >= 0 && t <= end); };
  for (const Keyframe& k : e.keyframes)
    if (outside(k.time)) in.fail_here("a keyframe of '" + e.name + "' lies outside its clip");
  for (const ContactInterval& c : e.contacts)
    if (outside(c.start) || outside(c.end))
      in.fail_here("a contact of '" + e.name + "' lies outside its clip");
}

void read_example(Reader& in, const Skeleton& skeleton, const Module& m, Example& e) {
  e.name = in.name("example name");
  e.motion.name = in.name("clip name");
  read_keyframes(in, e);
  if (e.keyframes.size() != m.keyframe_sequence.size())
    in.fail_here("example '" + e.name + "' has " + std::to_string(e.keyframes.size()) +
                 " keyframes, its module's sequence " + std::to_string(m.keyframe_sequence.size()));
  for (size_t k = 0; k < e.keyframes.size(); ++k)
    if (e.keyframes[k].kind != m.keyframe_sequence[k])
      in.fail_here("keyframe " + std::to_string(k) + " of '" + e.name +
                   "' differs from its module's sequence");
  read_contacts(in, e);
  e.parameters.resize(in.count(4, "parameters"));
  if (e.parameters.size() != m.parameters.size())
    in.fail_here("example '" + e.name + "' has " + std::to_string(e.parameters.size()) +
                 " parameters, its module " + std::to_string(m.parameters.size()));
  for (float& p : e.parameters) p = in.bounded_f32("a parameter", kMaxParameterMagnitude);
  read_frames(in, skeleton, e);
  check_times_in_clip(in, e);
}

void read_module(Reader& in, const Skeleton& skeleton, Module& m) {
  m.kind = read_enum<ModuleKind>(in, kModuleKindCount, "module kind");
  const uint32_t parameters = in.count(1, "parameters");
  if (parameters > static_cast<uint32_t>(kMaxBlendDims))
    in.fail_here(std::to_string(parameters) + " parameters, at most " +
                 std::to_string(kMaxBlendDims));
  m.parameters.resize(parameters);
  for (Parameter& p : m.parameters) p = read_enum<Parameter>(in, kParameterCount, "parameter");
  m.keyframe_sequence.resize(in.count(1, "sequence keyframes"));
  for (KeyframeKind& k : m.keyframe_sequence)
    k = read_enum<KeyframeKind>(in, kKeyframeKindCount, "keyframe kind");
  m.exit_keyframes.resize(in.count(4, "exit keyframes"));
  for (int& k : m.exit_keyframes) {
    k = in.i32();
    if (k < 0 || k >= static_cast<int>(m.keyframe_sequence.size()))
      in.fail_here("exit keyframe " + std::to_string(k) + " is not in the sequence");
  }
  constexpr size_t kMinExampleBytes = 4 + 4 + 4 + 4 + 4 + 8 + 4 + 1 + 48;
  const uint32_t examples = in.count(kMinExampleBytes, "examples");
  if (examples > static_cast<uint32_t>(kMaxBlendExamples))
    in.fail_here(std::to_string(examples) + " examples, at most " +
                 std::to_string(kMaxBlendExamples));
  m.examples.resize(examples);
  for (Example& e : m.examples) read_example(in, skeleton, m, e);
}

void read_modules(Reader& in, MotionSet& set) {
  set.modules.resize(in.count(1 + 4 * 4, "modules"));
  for (size_t i = 0; i < set.modules.size(); ++i) {
    read_module(in, set.skeleton, set.modules[i]);
    for (size_t k = 0; k < i; ++k)
      if (set.modules[k].kind == set.modules[i].kind)
        in.fail_here("module '" + std::string(module_name(set.modules[i].kind)) +
                     "' appears twice");
  }
}

void read_float_array(Reader& in, std::vector<float>& out, size_t n, std::string_view what) {
  in.need(n, 4, what);
  out.resize(n);
  for (float& v : out) v = in.bounded_f32(what, kMaxCoefficient);
}

// A scale is 1 / the examples' range in its parameter, within ±10,000: at
// least 1/20,000. It is 0 where the examples do not vary (the fit's mark,
// which the engine reads: the posture layer does that dimension), and then
// every example's normalised point (`points`, example-major as stored) is 0 in it.
void check_scales(const Reader& in, const BlendBasis& b) {
  constexpr float kMinScale = 0.4999f / kMaxParameterMagnitude;
  for (int k = 0; k < b.dims; ++k) {
    if (b.scale[k] != 0 && !(b.scale[k] >= kMinScale))
      in.fail_here("a scale is neither 0 nor at least 1/20000");
    for (int j = 0; j < b.examples && b.scale[k] == 0; ++j)
      if (b.points[size_t(j) * b.dims + k] != 0)
        in.fail_here("a point is not 0 in a dimension of scale 0");
  }
}

void read_basis(Reader& in, const Module& m, BlendBasis& b) {
  b.dims = static_cast<int>(in.u32());
  b.examples = static_cast<int>(in.u32());
  if (b.dims != static_cast<int>(m.parameters.size()) ||
      b.examples != static_cast<int>(m.examples.size()))
    in.fail_here("the basis of '" + std::string(module_name(m.kind)) + "' is for " +
                 std::to_string(b.dims) + " parameters and " + std::to_string(b.examples) +
                 " examples, the module has " + std::to_string(m.parameters.size()) + " and " +
                 std::to_string(m.examples.size()));
  const size_t d = b.dims, n = b.examples;
  read_float_array(in, b.offset, d, "offsets");
  read_float_array(in, b.scale, d, "scales");
  read_float_array(in, b.points, n * d, "points");
  check_scales(in, b);
  read_float_array(in, b.radius, n, "radii");
  for (float r : b.radius)
    if (!(r >= 1 / kMaxCoefficient)) in.fail_here("a radius is not positive");
  read_float_array(in, b.linear, n * (d + 1), "linear coefficients");
  read_float_array(in, b.radial, n * n, "radial coefficients");
  b.points = transposed(b.points, n, d);
  b.linear = transposed(b.linear, n, d + 1);
  b.radial = transposed(b.radial, n, n);
}

void read_bases(Reader& in, MotionSet& set) {
  const uint32_t n = in.u32();
  if (n != set.modules.size())
    in.fail_here(std::to_string(n) + " bases for " + std::to_string(set.modules.size()) +
                 " modules");
  for (Module& m : set.modules) read_basis(in, m, m.basis);
}

// The log map's half-angle is at most pi/2.
constexpr float kMaxTangent = 1.6f;

void read_root_samples(Reader& in, std::vector<RootSample>& out, size_t n) {
  constexpr size_t kFloats = 12;
  in.need(n, 4 * kFloats, "root samples");
  out.resize(n);
  for (RootSample& r : out) {
    float v[kFloats];
    in.floats(v, kFloats);
    if (!all_within(v, kFloats, kMaxDistance))
      in.fail_here("a root sample is not finite or beyond ±" + std::to_string(int(kMaxDistance)));
    r.frame.ground_position = {v[0], v[1]};
    r.frame.yaw = v[2];
    r.facing = {v[3], v[4]};
    r.pelvis_rotation = Eigen::Quaternionf(v[8], v[5], v[6], v[7]);
    r.pelvis_offset = {v[9], v[10], v[11]};
    if (std::abs(r.facing.squaredNorm() - 1) > 1e-3f ||
        std::abs(r.pelvis_rotation.squaredNorm() - 1) > 1e-3f)
      in.fail_here("a root sample's facing or pelvis rotation is not of unit length");
  }
}

// The joint tangents of `frames` frames into their blend rows.
void read_row_tangents(Reader& in, int joints, int frames, const BlendRowLayout& layout,
                       std::vector<float>& rows) {
  const size_t n = 3 * static_cast<size_t>(joints);
  in.need(frames, 4 * n, "tangents");
  rows.assign(static_cast<size_t>(frames) * layout.floats, 0);
  for (int f = 0; f < frames; ++f) {
    float* row = &rows[static_cast<size_t>(f) * layout.floats];
    in.floats(row, n);
    if (!all_within(row, n, kMaxTangent))
      in.fail_here("tangents are not finite or beyond ±" + std::to_string(int(kMaxTangent)));
  }
}

void read_blend_tracks(Reader& in, MotionSet& set) {
  const uint32_t n = in.u32();
  if (n != set.modules.size())
    in.fail_here(std::to_string(n) + " blend tracks for " + std::to_string(set.modules.size()) +
                 " modules");
  for (Module& m : set.modules) {
    BlendTracks& t = m.blend_tracks;
    const int joints = set.skeleton.joint_count();
    read_rotations(in, t.reference, joints);
    t.moving_translations.resize(in.count(8, "moving translation runs"));
    int next = 0;  // the runs ascend, apart
    for (JointRun& r : t.moving_translations) {
      r.first = in.i32();
      r.count = in.i32();
      if (r.first < next || r.count < 1 || r.count > joints - r.first)
        in.fail_here("moving translation runs are not ascending runs of joints");
      next = r.first + r.count + 1;
    }
    read_vectors(in, t.fixed_translation, joints, "fixed translations", kMaxDistance);
    t.layout = blend_row_layout(joints, t.moving_translations);
    t.rows.resize(m.examples.size());
    t.roots.resize(m.examples.size());
    for (size_t i = 0; i < m.examples.size(); ++i) {
      const Clip& clip = m.examples[i].motion;
      read_row_tangents(in, joints, clip.frame_count, t.layout, t.rows[i]);
      read_root_samples(in, t.roots[i], clip.frame_count);
    }
    derive_example_frames(m, t);
  }
}

// Named fields: a field this runtime does not know (a newer writer) is
// skipped; one the package lacks (an older writer) keeps its default.
void read_config(Reader& in, InterfaceConfig& config) {
  const uint32_t n = in.count(4 + 4, "config fields");
  for (uint32_t i = 0; i < n; ++i) {
    const std::string name = in.string("config name bytes");
    const float value = in.f32();
    for (const InterfaceConfigField& f : kInterfaceConfigFields) {
      if (f.name != name) continue;
      if (!f.allows(value)) in.fail_here(config_range_problem(f, value));
      config.*f.member = value;
    }
  }
}

struct SectionEntry {
  uint64_t offset = 0, size = 0;
  bool present = false;
};
constexpr int kSectionIds = 8;  // ids 1..7 known

void read_section_table(const uint8_t* data, size_t size, SectionEntry (&sections)[kSectionIds]) {
  const uint32_t count = load_u32(data + 12);
  if (count > (size - kPackageHeaderSize) / kPackageSectionEntrySize)
    fail("section table of " + std::to_string(count) + " entries overruns the file (" +
         std::to_string(size) + " bytes)");
  const size_t table_end = kPackageHeaderSize + count * kPackageSectionEntrySize;
  for (uint32_t i = 0; i < count; ++i) {
    const uint8_t* e = data + kPackageHeaderSize + i * kPackageSectionEntrySize;
    const uint32_t id = load_u32(e);
    const uint64_t offset = load_u64(e + 8), length = load_u64(e + 16);
    const std::string name(section_name(id));
    if (offset < table_end || offset > size || length > size - offset)
      fail("section '" + name + "' at " + std::to_string(offset) + " (" + std::to_string(length) +
           " bytes) overruns the file (" + std::to_string(size) + " bytes)");
    if (id == 0 || id >= kSectionIds) continue;  // a newer writer's section
    if (sections[id].present) fail("section '" + name + "' appears twice");
    sections[id] = {offset, length, true};
  }
}

void check_header(const uint8_t* data, size_t size) {
  if (size < kPackageHeaderSize)
    fail(std::to_string(size) + " bytes, shorter than the " + std::to_string(kPackageHeaderSize) +
         "-byte header");
  if (std::memcmp(data, kPackageMagic, sizeof kPackageMagic) != 0)
    fail("not a penmime package (bad magic)");
  const uint32_t version = load_u32(data + 8);
  if (version != kPackageFormatVersion)
    fail("format version " + std::to_string(version) + ", this runtime reads version " +
         std::to_string(kPackageFormatVersion));
  const uint64_t declared = load_u64(data + 16);
  if (declared != size)
    fail("the header says " + std::to_string(declared) + " bytes, the file has " +
         std::to_string(size) + (declared > size ? " (truncated)" : ""));
  if (load_u64(data + kPackageChecksumOffset) != package_checksum(data, size))
    fail("checksum mismatch (the file is corrupt)");
}

MotionSet parse(const uint8_t* data, size_t size) {
  check_header(data, size);
  SectionEntry sections[kSectionIds];
  read_section_table(data, size, sections);
  const auto section = [&](PackageSection id) {
    const SectionEntry& s = sections[static_cast<uint32_t>(id)];
    if (!s.present) fail("section '" + std::string(section_name(uint32_t(id))) + "' is missing");
    return Reader(data, s.offset, s.offset + s.size, section_name(uint32_t(id)));
  };
  MotionSet set;
  const auto read = [&](PackageSection id, auto&& body) {
    Reader in = section(id);
    body(in);
    in.expect_end();
  };
  read(PackageSection::provenance, [&](Reader& in) { read_provenance(in, set.provenance); });
  read(PackageSection::skeleton, [&](Reader& in) { read_skeleton(in, set.skeleton); });
  read(PackageSection::rig, [&](Reader& in) { read_rig(in, set); });
  read(PackageSection::modules, [&](Reader& in) { read_modules(in, set); });
  read(PackageSection::bases, [&](Reader& in) { read_bases(in, set); });
  read(PackageSection::config, [&](Reader& in) { read_config(in, set.config); });
  if (sections[static_cast<uint32_t>(PackageSection::blend_tracks)].present)
    read(PackageSection::blend_tracks, [&](Reader& in) { read_blend_tracks(in, set); });
  else
    prepare_blending(set);  // a package from before the section
  return set;
}

}  // namespace

// FNV-1a 64 on little-endian 64-bit words in four interleaved lanes: byte-wise
// FNV runs at under 1 GB/s, this at several. Each step is a bijection of its
// lane, so a change within one word (any single bit flip) always shows.
uint64_t package_checksum(const uint8_t* data, size_t size) {
  constexpr uint64_t kPrime = 0x100000001b3ull, kBasis = 0xcbf29ce484222325ull;
  const size_t words = size / 8;
  const auto word = [data](size_t i) {
    return i * 8 == kPackageChecksumOffset ? 0 : load_u64(data + i * 8);
  };
  // The lanes in four registers, not an array indexed by i % 4: that keeps
  // the four multiply chains independent, several times faster.
  uint64_t l0 = kBasis, l1 = kBasis, l2 = kBasis, l3 = kBasis;
  size_t i = 0;
  // The first four words hold the checksum word; after them every word is read as it is.
  for (; i + 4 <= words && i < 4; i += 4) {
    l0 = (l0 ^ word(i)) * kPrime;
    l1 = (l1 ^ word(i + 1)) * kPrime;
    l2 = (l2 ^ word(i + 2)) * kPrime;
    l3 = (l3 ^ word(i + 3)) * kPrime;
  }
  for (; i + 4 <= words; i += 4) {
    const uint8_t* p = data + i * 8;
    l0 = (l0 ^ load_u64(p)) * kPrime;
    l1 = (l1 ^ load_u64(p + 8)) * kPrime;
    l2 = (l2 ^ load_u64(p + 16)) * kPrime;
    l3 = (l3 ^ load_u64(p + 24)) * kPrime;
  }
  uint64_t lanes[4] = {l0, l1, l2, l3};
  for (; i < words; ++i) lanes[i % 4] = (lanes[i % 4] ^ word(i)) * kPrime;
  uint8_t tail[8] = {};
  std::memcpy(tail, data + words * 8, size % 8);
  uint64_t h = kBasis;
  const auto mix = [&h](uint64_t v) {
    for (int b = 0; b < 8; ++b) h = (h ^ ((v >> (8 * b)) & 0xff)) * kPrime;
  };
  for (uint64_t lane : lanes) mix(lane);
  mix(load_u64(tail));
  mix(size);
  return h;
}

PackageLoadResult load_package(const uint8_t* data, size_t size) {
  PackageLoadResult result;
  try {
    result.set = parse(data, size);
  } catch (const PackageError& e) {
    result.error = e.message;
  } catch (const std::bad_alloc&) {
    result.error = "package: out of memory while loading";
  }
  return result;
}

PackageLoadResult load_package_file(const std::string& path) {
  // An untrusted file, read as every reader reads one: a FIFO or a device is
  // refused before it is opened, and so is a file over kMaxInputBytes.
  std::string bytes;
  if (const std::string reason = read_input_file(path, bytes); !reason.empty())
    return {std::nullopt, path + ": " + reason};
  PackageLoadResult result =
      load_package(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  if (!result.set) result.error = path + ": " + result.error;
  return result;
}

}  // namespace penmime
