#pragma once
// The body part each joint of a skeleton plays (DESIGN §4, borrowing): the
// joint map retargeting pairs skeletons by. Found from joint names for the
// common schemes (Bandai-Namco `Hips`/`UpperLeg_L`, CMU `LHipJoint`/`LeftHip`,
// Mixamo `mixamorig:LeftUpLeg`, the studio rig `LeftUpLeg`, the glTF robot
// `UpperLeg.L`); where names do not decide, from the hierarchy in a standing
// pose (the two chains that reach lowest are the legs); an author's JSON
// override wins over both.

#include <Eigen/Core>
#include <array>
#include <span>
#include <string>
#include <vector>

#include "penmime/skeleton.h"

namespace penmime {

// Per side: -1 where the skeleton has no such joint.
struct LimbRoles {
  int clavicle = -1, shoulder = -1, elbow = -1, wrist = -1;
  int upper_leg = -1, knee = -1, ankle = -1, toe = -1;
};

struct RoleMap {
  int pelvis = -1, chest = -1, neck = -1, head = -1;
  std::vector<int> spine;  // the joints from the pelvis (exclusive) up to the chest (exclusive)
  std::array<LimbRoles, 2> sides;  // indexed by Foot: left, right
  std::string method;              // how it was found: "names", "hierarchy", "names and hierarchy"

  // (role name, joint) for every role with a joint, in body order: "pelvis",
  // "spine_1".., "chest", "neck", "head", "left_clavicle".. "right_toe".
  std::vector<std::pair<std::string, int>> entries() const;
  // The joint playing `role` (a name of entries()), or -1.
  int joint(const std::string& role) const;
  // Both legs down to the ankle, and the pelvis.
  bool has_legs() const;
};

// The role names an override may use (spine joints as one list, "spine").
const std::vector<std::string>& role_names();

// Roles of `skeleton`. `standing` holds the world position of every joint in
// a standing pose (+Y up, facing +Z); the hierarchy fallback needs it, names
// do not (pass an empty span to use names only).
RoleMap find_roles(const Skeleton& skeleton, std::span<const Eigen::Vector3f> standing);

// Applies an override {"pelvis": "Hips", "spine": ["Spine", "Spine1"],
// "left_knee": "LeftLeg", "right_toe": null, ...}; a null unmaps the role.
// Throws std::invalid_argument naming `origin` for an unknown role or joint.
void override_roles(RoleMap& roles, const Skeleton& skeleton, const std::string& override_json,
                    const std::string& origin);

// {"pelvis": "Hips", "spine": [...], ...}: the map by joint names, the form
// override_roles reads.
std::string roles_json(const RoleMap& roles, const Skeleton& skeleton);

}  // namespace penmime
