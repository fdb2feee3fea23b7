// BVH writer: ZXY rotation channels (local rotation = Rz * Rx * Ry), position
// channels only on the root and on joints whose translation is animated, so
// read(write(clip)) reproduces the clip.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unordered_set>

#include "penmime/pipeline/bvh.h"
#include "penmime/pipeline/file_write.h"
#include "penmime/pipeline/world_frame.h"

namespace penmime {
namespace {

// The reader names an End Site after its parent ("Hand_end"): a leaf named so
// is written as one.
bool is_end_site(const Skeleton& s, int j) {
  return j > 0 && s.child_count(j) == 0 && s.names[j] == s.names[s.parents[j]] + "_end";
}

// Joint names as BVH can hold them: a name is one token on its line, so a
// space becomes '_', a name that is a brace gets a '_' before it, and a name
// made equal to another by that gets "_2", "_3"... An End Site whose name,
// from its parent's, would repeat another is written as a joint.
struct BvhNames {
  std::vector<std::string> names;
  std::vector<bool> end_sites;
};

BvhNames bvh_names(const Skeleton& s) {
  BvhNames out{std::vector<std::string>(s.joint_count()), std::vector<bool>(s.joint_count())};
  std::unordered_set<std::string> used;
  for (int j = 0; j < s.joint_count(); ++j) {
    if (is_end_site(s, j) && !used.contains(out.names[s.parents[j]] + "_end")) {
      out.names[j] = out.names[s.parents[j]] + "_end";
      out.end_sites[j] = true;
    } else {
      std::string base = s.names[j];
      std::replace(base.begin(), base.end(), ' ', '_');
      if (base == "{" || base == "}") base = "_" + base;
      std::string name = base;
      for (int k = 2; used.contains(name); ++k) name = base + "_" + std::to_string(k);
      out.names[j] = name;
    }
    used.insert(out.names[j]);
  }
  return out;
}

// True when joint j's translation differs from its rest offset in some frame.
bool translation_animated(const Clip& clip, int j) {
  if (j == 0) return true;
  for (int f = 0; f < clip.frame_count; ++f)
    if ((clip.translation(f, j) - clip.skeleton.rest_offsets[j]).cwiseAbs().maxCoeff() > 0.0f)
      return true;
  return false;
}

// Euler angles (degrees) z, x, y with R = Rz(z) * Rx(x) * Ry(y).
Eigen::Vector3d zxy_degrees(const Eigen::Quaternionf& q) {
  const Eigen::Matrix3d r = q.cast<double>().normalized().toRotationMatrix();
  const double sx = std::clamp(r(2, 1), -1.0, 1.0);
  double x = std::asin(sx), y, z;
  if (std::abs(sx) < 1.0 - 1e-12) {
    y = std::atan2(-r(2, 0), r(2, 2));
    z = std::atan2(-r(0, 1), r(1, 1));
  } else {  // gimbal lock: y folds into z
    y = 0.0;
    z = std::atan2(r(1, 0), r(0, 0));
  }
  constexpr double deg = 180.0 / M_PI;
  return {z * deg, x * deg, y * deg};
}

// Formats at the end of `out`, whatever the length (an indent can be 1000 tabs).
void append(std::string& out, const char* fmt, auto... args) {
  const int n = std::snprintf(nullptr, 0, fmt, args...);
  if (n <= 0) return;
  const size_t at = out.size();
  out.resize(at + static_cast<size_t>(n) + 1);
  std::snprintf(out.data() + at, static_cast<size_t>(n) + 1, fmt, args...);
  out.resize(at + static_cast<size_t>(n));
}

void write_joint(const Clip& clip, const BvhNames& bvh, int j, const std::vector<bool>& animated,
                 int depth, std::string& out) {
  const Skeleton& s = clip.skeleton;
  const std::string indent(depth, '\t');
  const Eigen::Vector3f& o = s.rest_offsets[j];
  if (bvh.end_sites[j]) {
    out += indent + "End Site\n" + indent + "{\n";
    append(out, "%s\tOFFSET %.9g %.9g %.9g\n", indent.c_str(), o.x(), o.y(), o.z());
    out += indent + "}\n";
    return;
  }
  out += indent + (j == 0 ? "ROOT " : "JOINT ") + bvh.names[j] + "\n" + indent + "{\n";
  append(out, "%s\tOFFSET %.9g %.9g %.9g\n", indent.c_str(), o.x(), o.y(), o.z());
  out += indent +
         (animated[j] ? "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                      : "\tCHANNELS 3 Zrotation Xrotation Yrotation\n");
  for (int c = j + 1; c < s.joint_count(); ++c)
    if (s.parents[c] == j) write_joint(clip, bvh, c, animated, depth + 1, out);
  out += indent + "}\n";
}

}  // namespace

std::string format_bvh(const Clip& input) {
  // BVH has no transform above the root: bake it into the root joint.
  Clip baked;
  if (!input.root_parent.matrix().isIdentity()) {
    baked = input;
    bake_root_parent(baked, Eigen::Affine3f::Identity());
  }
  const Clip& clip = input.root_parent.matrix().isIdentity() ? input : baked;
  const Skeleton& s = clip.skeleton;
  std::vector<bool> animated(s.joint_count());
  for (int j = 0; j < s.joint_count(); ++j) animated[j] = translation_animated(clip, j);

  const BvhNames bvh = bvh_names(s);
  std::string out = "HIERARCHY\n";
  write_joint(clip, bvh, 0, animated, 0, out);
  append(out, "MOTION\nFrames: %d\nFrame Time: %.9g\n", clip.frame_count, clip.frame_time);
  for (int f = 0; f < clip.frame_count; ++f) {
    for (int j = 0; j < s.joint_count(); ++j) {
      if (bvh.end_sites[j]) continue;
      if (animated[j]) {
        const Eigen::Vector3f& t = clip.translation(f, j);
        append(out, "%.9g %.9g %.9g ", t.x(), t.y(), t.z());
      }
      const Eigen::Vector3d e = zxy_degrees(clip.rotation(f, j));
      append(out, "%.9g %.9g %.9g ", e.x(), e.y(), e.z());
    }
    out.back() = '\n';
  }
  return out;
}

void write_bvh(const Clip& clip, const std::string& path) {
  write_file_atomically(path, format_bvh(clip));
}

}  // namespace penmime
