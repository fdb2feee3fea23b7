#pragma once
// Normalisation of imported clips to the world frame of DESIGN §2: metres,
// +Y up, the figure facing +Z.
//
// Detection rule (README states it): glTF is in metres; a BVH figure whose
// standing height (median extent along up over sampled frames) is 0.5-3
// units is in metres, 90-300 centimetres, 40-90 inches; otherwise a skeleton
// with CMU's joint names (LHipJoint, lowerback) is in CMU units of 0.05644 m;
// anything else needs --units. Up is the axis from the feet to the head
// (joints named *head*, *toe*/*foot*/*ankle*); forward is (left - right) x up
// over the joints whose names differ only by side, snapped to an axis.

#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "penmime/pipeline/asset.h"

namespace penmime {

enum class Axis { pos_x, neg_x, pos_y, neg_y, pos_z, neg_z };

std::optional<Axis> parse_axis(const std::string& text);  // "+y", "-z", "y" ...
std::string axis_name(Axis axis);
Eigen::Vector3f axis_vector(Axis axis);

struct WorldFrameOptions {
  std::optional<double> metres_per_unit;  // --units
  std::optional<Axis> up;                 // --up
  std::optional<Axis> forward;            // --forward
};

// What normalisation found and applied, and how it decided.
struct WorldFrame {
  double metres_per_unit = 1.0;
  std::string units;         // "m", "cm", "in", "cmu", or "custom"
  std::string units_reason;  // e.g. "height 170.2 units in 100–250: centimetres"
  Axis up = Axis::pos_y;
  Axis forward = Axis::pos_z;
  std::string axes_reason;
  double standing_height_m = 0.0;  // median extent along up over sampled frames, metres
  Eigen::Affine3f applied = Eigen::Affine3f::Identity();  // file world -> DESIGN §2 world
};

// Detects (or takes from options) units and axes. Throws ImportError when
// the units cannot be detected and none were given.
WorldFrame detect_world_frame(const Asset& asset, const WorldFrameOptions& options);
// Converts every clip (and mesh) of the asset to metres, +Y up, facing +Z.
void apply_world_frame(Asset& asset, const WorldFrame& frame);

// Moves `to_world * clip.root_parent` into the root joint (its uniform scale
// into every translation), leaving root_parent the identity. Returns the scale.
float bake_root_parent(Clip& clip, const Eigen::Affine3f& to_world);

}  // namespace penmime
