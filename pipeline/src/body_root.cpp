#include "penmime/pipeline/body_root.h"

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "penmime/pipeline/joint_naming.h"
#include "penmime/pipeline/leg_joints.h"

namespace penmime {
namespace {

constexpr float kStillMetres = 1e-3f;
constexpr float kStillRadians = 0.1f * 3.14159265f / 180;

std::vector<int> chain_to_root(const Skeleton& s, int joint) {
  std::vector<int> chain;
  for (int j = joint; j >= 0; j = s.parents[j]) chain.push_back(j);
  std::reverse(chain.begin(), chain.end());
  return chain;
}

bool in_leg(const Skeleton& s, int joint, const std::array<Leg, 2>& legs) {
  for (const Leg& leg : legs)
    for (int j = joint; j >= 0; j = s.parents[j])
      if (j == leg.hip || j == leg.ankle) return true;
  return false;
}

// The spine's lowest joint: the first one named like a spine part that is
// neither in a leg nor above the hips.
int spine_base(const Skeleton& s, const std::array<Leg, 2>& legs) {
  const std::vector<int> above =
      chain_to_root(s, lowest_common_ancestor(s, {legs[0].hip, legs[1].hip}));
  for (int j : joints_named_like(s, {"spine", "back", "abdomen", "torso", "chest", "neck", "head"}))
    if (!in_leg(s, j, legs) && std::find(above.begin(), above.end(), j) == above.end()) return j;
  return -1;
}

std::string leg_names(const Skeleton& s, const Leg& leg) {
  std::string out = s.names[leg.hip];
  if (s.parents[leg.ankle] != leg.knee) out += " with its foot " + s.names[leg.ankle];
  return out;
}

}  // namespace

int lowest_common_ancestor(const Skeleton& s, const std::vector<int>& joints) {
  std::optional<std::vector<int>> common;
  for (int j : joints) {
    if (j < 0) continue;
    const std::vector<int> chain = chain_to_root(s, j);
    if (!common) common = chain;
    size_t n = 0;
    while (n < common->size() && n < chain.size() && (*common)[n] == chain[n]) ++n;
    common->resize(n);
  }
  return common && !common->empty() ? common->back() : -1;
}

BodyRoot find_body_root(const Skeleton& s) {
  std::array<Leg, 2> legs;
  try {
    legs = find_legs(s);
  } catch (const std::runtime_error&) {
    for (int j = 0; j < s.joint_count(); ++j)
      if (s.child_count(j) >= 2)
        return {j, "no legs found by name: the first joint where the skeleton branches"};
    return {0, "no legs found by name and no branching: the root joint"};
  }
  std::vector<int> held;
  for (const Leg& leg : legs)
    for (int j : {leg.hip, leg.knee, leg.ankle, leg.toe})
      if (j >= 0) held.push_back(j);
  const int spine = spine_base(s, legs);
  if (spine >= 0) held.push_back(spine);
  BodyRoot out;
  out.joint = lowest_common_ancestor(s, held);
  out.reason =
      "the lowest joint holding both legs (" + leg_names(s, legs[0]) + ", " +
      leg_names(s, legs[1]) + ")" +
      (spine >= 0 ? " and the spine (" + s.names[spine] + ")" : " (no spine found by name)");
  return out;
}

std::vector<int> moving_joints_above(const Clip& clip, int joint) {
  std::vector<int> out;
  const float metres = clip.root_parent.linear().col(0).norm();
  const float still = metres > 0 ? kStillMetres / metres : kStillMetres;
  for (int j : chain_to_root(clip.skeleton, joint)) {
    if (j == joint) break;
    bool moves = false;
    for (int f = 1; f < clip.frame_count && !moves; ++f)
      moves = (clip.translation(f, j) - clip.translation(0, j)).norm() > still ||
              clip.rotation(f, j).angularDistance(clip.rotation(0, j)) > kStillRadians;
    if (moves) out.push_back(j);
  }
  return out;
}

}  // namespace penmime
