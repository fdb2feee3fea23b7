#include "penmime/pipeline/leg_joints.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <string>

#include "penmime/pipeline/joint_naming.h"

namespace penmime {
namespace {

enum class Role { none, hip, knee, ankle, toe };

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool contains(const std::string& s, const char* part) {
  return s.find(part) != std::string::npos;
}

// The order matters: "UpperLeg" is a hip before "leg" makes a knee, and
// CMU's "LHipJoint" (pelvis to hip bone) is not the hip.
Role role_of(const std::string& name) {
  const std::string n = lower(name);
  if (n.size() > 4 && n.ends_with("_end")) return Role::none;  // End Sites, handled with the toe
  if (contains(n, "toe")) return Role::toe;
  if (contains(n, "foot") || contains(n, "ankle")) return Role::ankle;
  if (contains(n, "upleg") || contains(n, "upperleg") || contains(n, "thigh")) return Role::hip;
  if (contains(n, "knee") || contains(n, "lowerleg") || contains(n, "shin") || contains(n, "calf"))
    return Role::knee;
  if (contains(n, "hip") && !contains(n, "joint")) return Role::hip;
  if (contains(n, "leg")) return Role::knee;
  return Role::none;
}

// Of the candidates for a role, the first below `above` (the previous joint
// of the chain), else the first one.
int pick(const Skeleton& s, const std::vector<int>& candidates, int above) {
  for (int j : candidates)
    if (above >= 0 && s.descends_from(j, above)) return j;
  return candidates.empty() ? -1 : candidates.front();
}

int toe_tip(const Skeleton& s, int toe) {
  const int end = s.find(s.names[toe] + "_end");
  return end >= 0 && s.parents[end] == toe && s.rest_offsets[end].norm() > 1e-6f ? end : toe;
}

Leg find_leg(const Skeleton& s, const std::vector<int>& side, const char* side_name) {
  std::vector<int> hips, knees, ankles, toes;
  for (int j : side) {
    switch (role_of(s.names[j])) {
      case Role::hip:
        hips.push_back(j);
        break;
      case Role::knee:
        knees.push_back(j);
        break;
      case Role::ankle:
        ankles.push_back(j);
        break;
      case Role::toe:
        toes.push_back(j);
        break;
      case Role::none:
        break;
    }
  }
  Leg leg;
  leg.hip = pick(s, hips, -1);
  leg.knee = pick(s, knees, leg.hip);
  leg.ankle = pick(s, ankles, leg.knee);
  leg.toe = pick(s, toes, leg.ankle);
  const auto fail = [&](const std::string& what) {
    throw std::runtime_error(std::string("cannot find the ") + side_name + " leg: " + what +
                             " (expected names like LeftUpLeg/LeftLeg/LeftFoot, UpperLeg_L/"
                             "LowerLeg_L/Foot_L or LeftHip/LeftKnee/LeftAnkle)");
  };
  if (leg.hip < 0) fail("no hip or upper-leg joint");
  if (leg.knee < 0) fail("no knee or lower-leg joint");
  if (leg.ankle < 0) fail("no ankle or foot joint");
  if (!s.descends_from(leg.knee, leg.hip))
    fail("knee '" + s.names[leg.knee] + "' is not below hip '" + s.names[leg.hip] + "'");
  if (leg.toe >= 0) leg.toe = toe_tip(s, leg.toe);
  return leg;
}

}  // namespace

std::array<Leg, 2> find_legs(const Skeleton& skeleton) {
  std::vector<int> left, right;
  for (const auto& [l, r] : left_right_pairs(skeleton)) {
    left.push_back(l);
    right.push_back(r);
  }
  std::array<Leg, 2> legs;
  legs[static_cast<int>(Foot::left)] = find_leg(skeleton, left, "left");
  legs[static_cast<int>(Foot::right)] = find_leg(skeleton, right, "right");
  return legs;
}

}  // namespace penmime
