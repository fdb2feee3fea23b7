#include "penmime/pipeline/world_frame.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "penmime/forward_kinematics.h"
#include "penmime/pipeline/import_error.h"
#include "penmime/pipeline/joint_naming.h"

namespace penmime {
namespace {

constexpr double kCmuMetresPerUnit = 0.0254 / 0.45;  // CMU's FAQ: 1 unit = (1/0.45) inch

std::string format(const char* fmt, auto... args) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

// World positions (file units and axes) of every joint in frame 0 of the first clip.
std::vector<Eigen::Vector3f> first_frame_positions(const Asset& asset) {
  const Clip& clip = asset.clips.front();
  Pose pose;
  pose.resize(clip.joint_count(), clip.has_scales());
  frame_pose(clip, 0, pose);
  std::vector<Eigen::Affine3f> world(clip.joint_count());
  forward_kinematics(clip.skeleton, pose, clip.root_parent, world);
  std::vector<Eigen::Vector3f> out;
  for (const auto& m : world) out.push_back(m.translation());
  return out;
}

Axis nearest_axis(const Eigen::Vector3f& v) {
  int k;
  v.cwiseAbs().maxCoeff(&k);
  const bool positive = v[k] >= 0;
  return static_cast<Axis>(2 * k + (positive ? 0 : 1));
}

Eigen::Vector3f mean_of(const std::vector<Eigen::Vector3f>& p, const std::vector<int>& joints) {
  Eigen::Vector3f sum = Eigen::Vector3f::Zero();
  for (int j : joints) sum += p[j];
  return sum / static_cast<float>(joints.size());
}

// Up: from the mean of the feet to the head. Returns false when the names do
// not show a head and feet.
bool detect_up(const Skeleton& s, const std::vector<Eigen::Vector3f>& p, Axis& up) {
  const std::vector<int> head = joints_named_like(s, {"head"});
  const std::vector<int> feet = joints_named_like(s, {"toe", "foot", "ankle"});
  if (head.empty() || feet.empty()) return false;
  const Eigen::Vector3f v = mean_of(p, head) - mean_of(p, feet);
  if (v.norm() <= 0) return false;
  up = nearest_axis(v);
  return true;
}

// Forward: (left - right) x up, summed over the left/right joint pairs,
// snapped to the nearest axis perpendicular to up.
bool detect_forward(const Skeleton& s, const std::vector<Eigen::Vector3f>& p, Axis up,
                    Axis& forward) {
  Eigen::Vector3f lateral = Eigen::Vector3f::Zero();
  for (const auto& [l, r] : left_right_pairs(s)) lateral += p[l] - p[r];
  const Eigen::Vector3f u = axis_vector(up);
  Eigen::Vector3f f = lateral.cross(u);
  f -= f.dot(u) * u;
  if (f.norm() < 1e-6f * (1 + lateral.norm())) return false;
  forward = nearest_axis(f);
  return true;
}

// World positions of the mesh vertices (skinned or rigid) for one posed frame.
void posed_mesh_points(const Asset& asset, const std::vector<Eigen::Affine3f>& world,
                       std::vector<Eigen::Vector3f>& out) {
  for (const MeshPrimitive& m : asset.meshes) {
    const bool skinned = !m.joints.empty() && m.joints.size() == m.positions.size();
    for (size_t v = 0; v < m.positions.size(); ++v) {
      if (!skinned) {
        const Eigen::Affine3f to_world =
            m.rigid_joint >= 0 ? world[m.rigid_joint] * m.bind : m.bind;
        out.push_back(to_world * m.positions[v]);
        continue;
      }
      Eigen::Vector3f p = Eigen::Vector3f::Zero();
      for (int k = 0; k < 4; ++k) {
        const int j = m.joints[v][k];
        if (m.weights[v][k] <= 0 || j >= static_cast<int>(world.size())) continue;
        const Eigen::Affine3f skin(world[j].matrix() * asset.inverse_bind_matrices[j]);
        p += m.weights[v][k] * (skin * m.positions[v]);
      }
      out.push_back(p);
    }
  }
}

// Standing height: the median, over frames sampled from every clip, of the
// figure's extent along `up` (its mesh when it has one, else its joints). The
// median ignores a crouched first frame or raised arms in a few frames.
double standing_height(const Asset& asset, Axis up) {
  const Eigen::Vector3f u = axis_vector(up);
  const bool use_mesh =
      !asset.meshes.empty() &&
      asset.inverse_bind_matrices.size() == static_cast<size_t>(asset.skeleton().joint_count());
  std::vector<double> extents;
  std::vector<Eigen::Vector3f> points;
  for (const Clip& clip : asset.clips) {
    Pose pose;
    pose.resize(clip.joint_count(), clip.has_scales());
    std::vector<Eigen::Affine3f> world(clip.joint_count());
    const int samples = use_mesh ? 4 : 32;
    const int step = std::max(1, clip.frame_count / samples);
    for (int f = 0; f < clip.frame_count; f += step) {
      frame_pose(clip, f, pose);
      forward_kinematics(clip.skeleton, pose, clip.root_parent, world);
      points.clear();
      if (use_mesh)
        posed_mesh_points(asset, world, points);
      else
        for (const auto& m : world) points.push_back(m.translation());
      float lo = INFINITY, hi = -INFINITY;
      for (const auto& p : points) {
        lo = std::min(lo, p.dot(u));
        hi = std::max(hi, p.dot(u));
      }
      extents.push_back(hi - lo);
    }
  }
  std::nth_element(extents.begin(), extents.begin() + extents.size() / 2, extents.end());
  return extents[extents.size() / 2];
}

void detect_units(const Skeleton& s, double height, WorldFrame& wf) {
  struct Range {
    double lo, hi, metres;
    const char* units;
    const char* label;
  };
  static constexpr Range ranges[] = {{0.5, 3.0, 1.0, "m", "metres"},
                                     {90.0, 300.0, 0.01, "cm", "centimetres"},
                                     {40.0, 90.0, 0.0254, "in", "inches"}};
  for (const Range& r : ranges)
    if (height >= r.lo && height <= r.hi) {
      wf.metres_per_unit = r.metres;
      wf.units = r.units;
      wf.units_reason = format("height %.4g units lies in %g-%g: %s", height, r.lo, r.hi, r.label);
      return;
    }
  if (has_cmu_names(s)) {
    wf.metres_per_unit = kCmuMetresPerUnit;
    wf.units = "cmu";
    wf.units_reason = format("height %.4g units and CMU joint names: CMU units of %.5f m", height,
                             kCmuMetresPerUnit);
    return;
  }
  wf.units.clear();
  wf.units_reason = format("height %.4g units matches no known unit", height);
}

// Rotation taking `up` to +Y and `forward` to +Z.
Eigen::Matrix3f axes_rotation(Axis up, Axis forward) {
  const Eigen::Vector3f u = axis_vector(up), f = axis_vector(forward);
  Eigen::Matrix3f r;
  r.row(0) = u.cross(f);
  r.row(1) = u;
  r.row(2) = f;
  return r;
}

}  // namespace

std::optional<Axis> parse_axis(const std::string& text) {
  std::string t = text;
  bool negative = false;
  if (!t.empty() && (t[0] == '+' || t[0] == '-')) {
    negative = t[0] == '-';
    t.erase(0, 1);
  }
  if (t.size() != 1) return std::nullopt;
  const int k = std::string("xyz").find(static_cast<char>(std::tolower(t[0])));
  if (k < 0) return std::nullopt;
  return static_cast<Axis>(2 * k + (negative ? 1 : 0));
}

std::string axis_name(Axis axis) {
  const int k = static_cast<int>(axis);
  return std::string(k % 2 ? "-" : "+") + "XYZ"[k / 2];
}

Eigen::Vector3f axis_vector(Axis axis) {
  const int k = static_cast<int>(axis);
  Eigen::Vector3f v = Eigen::Vector3f::Zero();
  v[k / 2] = k % 2 ? -1.0f : 1.0f;
  return v;
}

WorldFrame detect_world_frame(const Asset& asset, const WorldFrameOptions& options) {
  WorldFrame wf;
  const Skeleton& s = asset.skeleton();
  const std::vector<Eigen::Vector3f> p = first_frame_positions(asset);

  std::string up_reason, forward_reason;
  if (options.up) {
    wf.up = *options.up;
    up_reason = "up " + axis_name(wf.up) + " given";
  } else if (detect_up(s, p, wf.up)) {
    up_reason = "up " + axis_name(wf.up) + " from feet to head";
  } else {
    wf.up = Axis::pos_y;
    up_reason = "up +Y assumed (no head or foot joints by name)";
  }
  if (options.forward) {
    wf.forward = *options.forward;
    forward_reason = "forward " + axis_name(wf.forward) + " given";
  } else if (detect_forward(s, p, wf.up, wf.forward)) {
    forward_reason = "forward " + axis_name(wf.forward) + " from the left/right joints";
  } else {
    wf.forward = std::abs(axis_vector(wf.up).z()) > 0 ? Axis::pos_x : Axis::pos_z;
    forward_reason = "forward " + axis_name(wf.forward) + " assumed (no left/right joints by name)";
  }
  if (std::abs(axis_vector(wf.up).dot(axis_vector(wf.forward))) > 0)
    throw_import_error(asset.path, 0,
                       "up " + axis_name(wf.up) + " and forward " + axis_name(wf.forward) +
                           " are not perpendicular");
  wf.axes_reason = up_reason + "; " + forward_reason;

  const double height = standing_height(asset, wf.up);
  if (options.metres_per_unit) {
    wf.metres_per_unit = *options.metres_per_unit;
    wf.units = "custom";
    wf.units_reason = format("%g m per unit given", wf.metres_per_unit);
  } else if (asset.format == SourceFormat::gltf) {
    wf.metres_per_unit = 1.0;
    wf.units = "m";
    wf.units_reason = "glTF is in metres by definition";
  } else {
    detect_units(s, height, wf);
    if (wf.units.empty())
      throw_import_error(asset.path, 0,
                         wf.units_reason + "; give the scale with --units METRES_PER_UNIT");
  }
  wf.standing_height_m = height * wf.metres_per_unit;
  wf.applied = Eigen::Affine3f::Identity();
  wf.applied.linear() = axes_rotation(wf.up, wf.forward) * static_cast<float>(wf.metres_per_unit);
  return wf;
}

float bake_root_parent(Clip& clip, const Eigen::Affine3f& to_world) {
  const Eigen::Affine3f m = to_world * clip.root_parent;
  const float s = std::cbrt(m.linear().determinant());
  const Eigen::Matrix3f r = m.linear() / s;
  const Eigen::Quaternionf q(r);
  for (auto& t : clip.translations) t *= s;
  for (auto& o : clip.skeleton.rest_offsets) o *= s;
  const int joints = clip.joint_count();
  for (int f = 0; f < clip.frame_count; ++f) {
    const size_t root = static_cast<size_t>(f) * joints;
    clip.translations[root] = r * clip.translations[root] + m.translation();
    clip.rotations[root] = (q * clip.rotations[root]).normalized();
  }
  clip.root_parent = Eigen::Affine3f::Identity();
  return s;
}

void apply_world_frame(Asset& asset, const WorldFrame& frame) {
  float s = 1.0f;
  for (Clip& clip : asset.clips) s = bake_root_parent(clip, frame.applied);
  // Skinning stays exact when the scale taken out of the joints goes into the
  // bind matrices: world_new(j) = applied * world_file(j) * Scale(1/s).
  const Eigen::Affine3f scale(Eigen::Scaling(s));
  for (Eigen::Matrix4f& ibm : asset.inverse_bind_matrices) ibm = scale.matrix() * ibm;
  for (MeshPrimitive& mesh : asset.meshes)
    mesh.bind = mesh.rigid_joint >= 0 ? scale * mesh.bind : frame.applied * mesh.bind;
  // Values a float holds in the file's units may not hold in metres (1e38 cm).
  for (const Clip& clip : asset.clips)
    for (const Eigen::Vector3f& t : clip.translations)
      if (!t.allFinite())
        throw_import_error(asset.path, 0,
                           "clip '" + clip.name + "': a position is too large once in metres");
}

}  // namespace penmime
