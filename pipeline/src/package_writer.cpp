#include "penmime/pipeline/package_writer.h"

#include <bit>
#include <stdexcept>
#include <string_view>

#include "penmime/package.h"
#include "penmime/pipeline/file_write.h"
#include "penmime/pose_blend.h"

namespace penmime {
namespace {

// Little-endian appends, whatever the host.
class Writer {
 public:
  std::vector<uint8_t> bytes;

  void u8(uint8_t v) { bytes.push_back(v); }
  void u32(uint32_t v) {
    for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  void u64(uint64_t v) {
    u32(static_cast<uint32_t>(v));
    u32(static_cast<uint32_t>(v >> 32));
  }
  void i32(int32_t v) { u32(static_cast<uint32_t>(v)); }
  void i64(int64_t v) { u64(static_cast<uint64_t>(v)); }
  void f32(float v) { u32(std::bit_cast<uint32_t>(v)); }
  void f64(double v) { u64(std::bit_cast<uint64_t>(v)); }
  void count(size_t n) {
    if (n > UINT32_MAX) throw std::invalid_argument("write_package: a count exceeds 2^32");
    u32(static_cast<uint32_t>(n));
  }
  void string(std::string_view s) {
    count(s.size());
    bytes.insert(bytes.end(), s.begin(), s.end());
  }
  void floats(const float* v, size_t n) {
    for (size_t i = 0; i < n; ++i) f32(v[i]);
  }
  void floats(const std::vector<float>& v) { floats(v.data(), v.size()); }
  void patch_u64(size_t at, uint64_t v) {
    for (int i = 0; i < 8; ++i) bytes[at + i] = static_cast<uint8_t>(v >> (8 * i));
  }
};

void write_provenance(Writer& out, const Provenance& p) {
  out.u64(p.source_hash);
  out.i64(p.build_time);
  out.string(p.tool_version);
  out.string(p.set_name);
}

void write_skeleton(Writer& out, const Skeleton& s) {
  out.count(s.joint_count());
  for (int j = 0; j < s.joint_count(); ++j) {
    out.string(s.names[j]);
    out.i32(s.parents[j]);
    out.floats(s.rest_offsets[j].data(), 3);
  }
}

void write_rig(Writer& out, const MotionSet& set) {
  out.i32(set.pelvis);
  out.floats(set.facing_in_pelvis.data(), 3);
  for (const Leg& leg : set.legs) {
    out.i32(leg.hip);
    out.i32(leg.knee);
    out.i32(leg.ankle);
    out.i32(leg.toe);
  }
}

void write_frames(Writer& out, const Clip& clip) {
  out.f64(clip.frame_time);
  out.count(clip.frame_count);
  out.u8(clip.has_scales() ? 1 : 0);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 3; ++r) out.f32(clip.root_parent.matrix()(r, c));
  for (const Eigen::Quaternionf& q : clip.rotations) out.floats(q.coeffs().data(), 4);
  for (const Eigen::Vector3f& t : clip.translations) out.floats(t.data(), 3);
  for (const Eigen::Vector3f& s : clip.scales) out.floats(s.data(), 3);
}

void check_frames(const Example& e, const Skeleton& skeleton) {
  const Clip& c = e.motion;
  const size_t n = static_cast<size_t>(c.frame_count) * skeleton.joint_count();
  if (c.joint_count() != skeleton.joint_count() || c.rotations.size() != n ||
      c.translations.size() != n || (c.has_scales() && c.scales.size() != n))
    throw std::invalid_argument("write_package: example '" + e.name +
                                "' does not hold frames of the set's skeleton");
}

void write_example(Writer& out, const Example& e) {
  out.string(e.name);
  out.string(e.motion.name);
  out.count(e.keyframes.size());
  for (const Keyframe& k : e.keyframes) {
    out.u8(static_cast<uint8_t>(k.kind));
    out.f32(k.time);
  }
  out.count(e.contacts.size());
  for (const ContactInterval& c : e.contacts) {
    out.u8(static_cast<uint8_t>(c.foot));
    out.f32(c.start);
    out.f32(c.end);
  }
  out.count(e.parameters.size());
  out.floats(e.parameters);
  write_frames(out, e.motion);
}

void write_modules(Writer& out, const MotionSet& set) {
  out.count(set.modules.size());
  for (const Module& m : set.modules) {
    out.u8(static_cast<uint8_t>(m.kind));
    out.count(m.parameters.size());
    for (Parameter p : m.parameters) out.u8(static_cast<uint8_t>(p));
    out.count(m.keyframe_sequence.size());
    for (KeyframeKind k : m.keyframe_sequence) out.u8(static_cast<uint8_t>(k));
    out.count(m.exit_keyframes.size());
    for (int k : m.exit_keyframes) out.i32(k);
    out.count(m.examples.size());
    for (const Example& e : m.examples) {
      check_frames(e, set.skeleton);
      write_example(out, e);
    }
  }
}

void write_bases(Writer& out, const MotionSet& set) {
  out.count(set.modules.size());
  for (const Module& m : set.modules) {
    const BlendBasis& b = m.basis;
    const size_t n = b.examples, d = b.dims;
    if (b.points.size() != d * n || b.linear.size() != (d + 1) * n || b.radial.size() != n * n)
      throw std::invalid_argument("write_package: the blend basis of '" +
                                  std::string(module_name(m.kind)) +
                                  "' does not match its dimensions");
    out.i32(b.dims);
    out.i32(b.examples);
    out.floats(b.offset);
    out.floats(b.scale);
    out.floats(transposed(b.points, d, n));
    out.floats(b.radius);
    out.floats(transposed(b.linear, d + 1, n));
    out.floats(transposed(b.radial, n, n));
  }
}

void write_root_sample(Writer& out, const RootSample& r) {
  out.floats(r.frame.ground_position.data(), 2);
  out.f32(r.frame.yaw);
  out.floats(r.facing.data(), 2);
  out.floats(r.pelvis_rotation.coeffs().data(), 4);
  out.floats(r.pelvis_offset.data(), 3);
}

// Computed here from the examples written, so they always match them: the
// runtime reads them instead of computing them at every load.
void write_blend_tracks(Writer& out, const MotionSet& set) {
  out.count(set.modules.size());
  for (const Module& m : set.modules) {
    const BlendTracks t = make_blend_tracks(set, m);
    for (const Eigen::Quaternionf& q : t.reference) out.floats(q.coeffs().data(), 4);
    out.count(t.moving_translations.size());
    for (const JointRun& r : t.moving_translations) {
      out.i32(r.first);
      out.i32(r.count);
    }
    for (const Eigen::Vector3f& v : t.fixed_translation) out.floats(v.data(), 3);
    const size_t tangent_floats = 3 * static_cast<size_t>(set.skeleton.joint_count());
    for (size_t i = 0; i < m.examples.size(); ++i) {
      for (size_t row = 0; row < t.rows[i].size(); row += t.layout.floats)
        out.floats(&t.rows[i][row], tangent_floats);
      for (const RootSample& r : t.roots[i]) write_root_sample(out, r);
    }
  }
}

// Fixed order, but named: readers skip names they do not know.
void write_config(Writer& out, const InterfaceConfig& c) {
  out.count(std::size(kInterfaceConfigFields));
  for (const InterfaceConfigField& f : kInterfaceConfigFields) {
    out.string(f.name);
    out.f32(c.*f.member);
  }
}

}  // namespace

std::vector<uint8_t> write_package(const MotionSet& set) {
  using Section = std::pair<PackageSection, void (*)(Writer&, const MotionSet&)>;
  const Section sections[] = {
      {PackageSection::provenance,
       [](Writer& w, const MotionSet& s) { write_provenance(w, s.provenance); }},
      {PackageSection::skeleton,
       [](Writer& w, const MotionSet& s) { write_skeleton(w, s.skeleton); }},
      {PackageSection::rig, write_rig},
      {PackageSection::modules, write_modules},
      {PackageSection::bases, write_bases},
      {PackageSection::config, [](Writer& w, const MotionSet& s) { write_config(w, s.config); }},
      {PackageSection::blend_tracks, write_blend_tracks},
  };
  Writer out;
  out.bytes.assign(kPackageMagic, kPackageMagic + sizeof kPackageMagic);
  out.u32(kPackageFormatVersion);
  out.count(std::size(sections));
  out.u64(0);  // file size, patched below
  out.u64(0);  // checksum, patched below
  const size_t table = out.bytes.size();
  for (const auto& [id, write] : sections) {
    out.u32(static_cast<uint32_t>(id));
    out.u32(0);  // reserved
    out.u64(0);  // offset, patched below
    out.u64(0);  // size, patched below
  }
  for (size_t i = 0; i < std::size(sections); ++i) {
    const size_t begin = out.bytes.size();
    sections[i].second(out, set);
    const size_t entry = table + i * kPackageSectionEntrySize;
    out.patch_u64(entry + 8, begin);
    out.patch_u64(entry + 16, out.bytes.size() - begin);
  }
  out.patch_u64(16, out.bytes.size());
  out.patch_u64(kPackageChecksumOffset, package_checksum(out.bytes.data(), out.bytes.size()));

  const PackageLoadResult check = load_package(out.bytes.data(), out.bytes.size());
  if (!check)
    throw std::invalid_argument("write_package: the runtime would refuse this set: " + check.error);
  return out.bytes;
}

void save_package(const MotionSet& set, const std::string& path) {
  std::vector<uint8_t> bytes;
  try {
    bytes = write_package(set);
  } catch (const std::invalid_argument& e) {
    std::string_view why = e.what();
    if (why.starts_with("write_package: ")) why.remove_prefix(15);
    throw ExportError(path + ": cannot export: " + std::string(why));
  }
  write_file_atomically(
      path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace penmime
