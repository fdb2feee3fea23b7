#include "penmime/pipeline/joint_roles.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "penmime/pipeline/body_root.h"
#include "penmime/pipeline/joint_naming.h"

namespace penmime {
namespace {

enum class Limb {
  none,
  clavicle,
  shoulder_or_clavicle,
  shoulder,
  elbow,
  wrist,
  upper_leg,
  knee,
  ankle,
  toe
};

// The name without a namespace prefix ("mixamorig:LeftUpLeg"), lower-cased.
std::string plain(const std::string& name) {
  std::string s = name.substr(name.rfind(':') == std::string::npos ? 0 : name.rfind(':') + 1);
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

bool has(const std::string& s, const char* part) {
  return s.find(part) != std::string::npos;
}

bool is_end_site(const std::string& name) {
  return name.size() > 4 && name.ends_with("_end");
}

// The order matters: "UpperLeg" is an upper leg before "leg" makes a knee,
// "ForeArm" an elbow before "arm" makes a shoulder; CMU's "LHipJoint" (the
// pelvis-to-hip bone) and fingers play no role.
Limb limb_of(const std::string& name) {
  const std::string n = plain(name);
  if (is_end_site(n)) return Limb::none;
  for (const char* finger : {"thumb", "index", "middle", "ring", "pinky", "finger", "palm"})
    if (has(n, finger)) return Limb::none;
  if (has(n, "toe")) return Limb::toe;
  if (has(n, "foot") || has(n, "ankle")) return Limb::ankle;
  if (has(n, "upleg") || has(n, "upperleg") || has(n, "thigh")) return Limb::upper_leg;
  if (has(n, "hip")) return has(n, "joint") ? Limb::none : Limb::upper_leg;
  if (has(n, "knee") || has(n, "leg") || has(n, "shin") || has(n, "calf")) return Limb::knee;
  if (has(n, "collar") || has(n, "clavicle")) return Limb::clavicle;
  if (has(n, "forearm") || has(n, "lowerarm") || has(n, "elbow")) return Limb::elbow;
  if (has(n, "shoulder")) return Limb::shoulder_or_clavicle;
  if (has(n, "arm")) return Limb::shoulder;
  if (has(n, "wrist") || has(n, "hand")) return Limb::wrist;
  return Limb::none;
}

// The first candidate below `above` (the chain's previous joint), else the first.
int pick(const Skeleton& s, const std::vector<int>& candidates, int above) {
  for (int j : candidates)
    if (s.descends_from(j, above)) return j;
  return candidates.empty() ? -1 : candidates.front();
}

LimbRoles limb_roles_by_name(const Skeleton& s, const std::vector<int>& side) {
  std::array<std::vector<int>, 10> found;
  for (int j : side) found[static_cast<int>(limb_of(s.names[j]))].push_back(j);
  const auto& get = [&](Limb l) -> std::vector<int>& { return found[static_cast<int>(l)]; };
  // "Shoulder" is the collar bone unless the side has a collar (CMU: LeftCollar, LeftShoulder).
  std::vector<int>& shoulders = get(Limb::shoulder_or_clavicle);
  std::vector<int>& target =
      get(Limb::clavicle).empty() ? get(Limb::clavicle) : get(Limb::shoulder);
  target.insert(target.begin(), shoulders.begin(), shoulders.end());
  LimbRoles r;
  r.clavicle = pick(s, get(Limb::clavicle), -1);
  r.shoulder = pick(s, get(Limb::shoulder), r.clavicle);
  r.elbow = pick(s, get(Limb::elbow), r.shoulder);
  r.wrist = pick(s, get(Limb::wrist), r.elbow);
  r.upper_leg = pick(s, get(Limb::upper_leg), -1);
  r.knee = pick(s, get(Limb::knee), r.upper_leg);
  r.ankle = pick(s, get(Limb::ankle), r.knee);  // an IK rig's foot need not descend from the knee
  r.toe = pick(s, get(Limb::toe), r.ankle);
  if (r.knee >= 0 && !s.descends_from(r.knee, r.upper_leg)) r.knee = -1;
  if (r.toe >= 0 && !s.descends_from(r.toe, r.ankle)) r.toe = -1;
  return r;
}

int first_center_named(const Skeleton& s, const std::vector<bool>& sided, const char* part) {
  for (int j = 0; j < s.joint_count(); ++j)
    if (!sided[j] && !is_end_site(s.names[j]) && has(plain(s.names[j]), part)) return j;
  return -1;
}

std::vector<int> children(const Skeleton& s, int joint) {
  std::vector<int> out;
  for (int j = joint + 1; j < s.joint_count(); ++j)
    if (s.parents[j] == joint && !is_end_site(s.names[j])) out.push_back(j);
  return out;
}

// The highest point of `joint`'s subtree in the standing pose.
float subtree_top(const Skeleton& s, std::span<const Eigen::Vector3f> p, int joint) {
  float top = p[joint].y();
  for (int j = joint + 1; j < s.joint_count(); ++j)
    if (s.descends_from(j, joint)) top = std::max(top, p[j].y());
  return top;
}

// The chain from `joint` down, following at each branch the child that
// reaches highest (`up`) or lowest.
std::vector<int> chain_from(const Skeleton& s, std::span<const Eigen::Vector3f> p, int joint,
                            bool up) {
  std::vector<int> chain{joint};
  for (std::vector<int> c = children(s, joint); !c.empty(); c = children(s, chain.back())) {
    const auto key = [&](int j) {
      float v = p[j].y();
      for (int k = j + 1; k < s.joint_count(); ++k)
        if (s.descends_from(k, j)) v = up ? std::max(v, p[k].y()) : std::min(v, p[k].y());
      return up ? v : -v;
    };
    chain.push_back(
        *std::max_element(c.begin(), c.end(), [&](int a, int b) { return key(a) < key(b); }));
  }
  return chain;
}

// Roles found by hierarchy, and the figure's left direction they were sided by.
struct Found : RoleMap {
  Eigen::Vector3f left = Eigen::Vector3f::UnitX();
};

// The legs: the two lowest chain ends on different branches, their common
// ancestor the pelvis; each chain read from its end: toe, ankle, knee, upper leg.
bool legs_by_hierarchy(const Skeleton& s, std::span<const Eigen::Vector3f> p, Found& r) {
  std::vector<int> leaves;
  for (int j = 0; j < s.joint_count(); ++j)
    if (!is_end_site(s.names[j]) && children(s, j).empty()) leaves.push_back(j);
  std::sort(leaves.begin(), leaves.end(), [&](int a, int b) { return p[a].y() < p[b].y(); });
  for (size_t a = 0; a < leaves.size(); ++a)
    for (size_t b = a + 1; b < leaves.size(); ++b) {
      const int pelvis = lowest_common_ancestor(s, {leaves[a], leaves[b]});
      std::array<std::vector<int>, 2> chains;
      for (int k = 0; k < 2; ++k)
        for (int j = k == 0 ? leaves[a] : leaves[b]; j != pelvis; j = s.parents[j])
          chains[k].insert(chains[k].begin(), j);
      if (chains[0].size() < 3 || chains[1].size() < 3) continue;
      r.pelvis = pelvis;
      // The planted foot's toes point forward (a swinging foot may point
      // anywhere); the figure's left is up x forward (+X facing +Z).
      const std::vector<int>& planted =
          p[chains[0].back()].y() <= p[chains[1].back()].y() ? chains[0] : chains[1];
      Eigen::Vector3f forward = Eigen::Vector3f::Zero();
      if (planted.size() >= 4) forward = p[planted.back()] - p[planted[planted.size() - 2]];
      forward.y() = 0;
      if (forward.norm() < 1e-6f) forward = Eigen::Vector3f::UnitZ();
      r.left = Eigen::Vector3f::UnitY().cross(forward.normalized());
      for (const std::vector<int>& c : chains) {
        const bool left = (p[c.front()] - p[pelvis]).dot(r.left) > 0;
        LimbRoles& side = r.sides[left ? 0 : 1];
        const size_t n = c.size();
        const bool toe = n >= 4;
        side.toe = toe ? c[n - 1] : -1;
        side.ankle = c[n - 1 - toe];
        side.knee = c[n - 2 - toe];
        side.upper_leg = c[n - 3 - toe];
      }
      return r.sides[0].ankle >= 0 && r.sides[1].ankle >= 0;
    }
  return false;
}

// Above the pelvis: the branch reaching highest is the spine, up to the
// joint where it branches (the chest); the chest's highest branch is the neck
// and head, the others the arms (collar, shoulder, elbow, wrist).
void upper_body_by_hierarchy(const Skeleton& s, std::span<const Eigen::Vector3f> p, Found& r) {
  std::vector<int> up;
  for (int c : children(s, r.pelvis)) {
    bool leg = false;
    for (const LimbRoles& side : r.sides)
      leg = leg || c == side.upper_leg || s.descends_from(side.upper_leg, c);
    if (!leg) up.push_back(c);
  }
  if (up.empty()) return;
  int j = *std::max_element(up.begin(), up.end(), [&](int a, int b) {
    return subtree_top(s, p, a) < subtree_top(s, p, b);
  });
  for (; children(s, j).size() == 1; j = children(s, j).front()) r.spine.push_back(j);
  if (children(s, j).size() < 2) return;
  r.chest = j;
  std::vector<int> branches = children(s, j);
  std::sort(branches.begin(), branches.end(),
            [&](int a, int b) { return subtree_top(s, p, a) > subtree_top(s, p, b); });
  const std::vector<int> head = chain_from(s, p, branches[0], true);
  r.head = head.back();
  r.neck = head.size() > 1 ? head.front() : -1;
  for (size_t b = 1; b < branches.size() && b < 3; ++b) {
    const std::vector<int> arm = chain_from(s, p, branches[b], false);
    LimbRoles& side = r.sides[(p[branches[b]] - p[j]).dot(r.left) > 0 ? 0 : 1];
    const bool collar = arm.size() >= 4;
    if (arm.size() < 3) continue;
    side.clavicle = collar ? arm[0] : -1;
    side.shoulder = arm[collar];
    side.elbow = arm[collar + 1];
    side.wrist = arm[collar + 2];
  }
}

void center_by_name(const Skeleton& s, RoleMap& r) {
  std::vector<bool> sided(s.joint_count(), false);
  for (const auto& [l, rr] : left_right_pairs(s)) sided[l] = sided[rr] = true;
  r.head = first_center_named(s, sided, "head");
  r.neck = first_center_named(s, sided, "neck");
  const LimbRoles &L = r.sides[0], &R = r.sides[1];
  const int arm_l = L.clavicle >= 0 ? L.clavicle : L.shoulder;
  const int arm_r = R.clavicle >= 0 ? R.clavicle : R.shoulder;
  if (arm_l >= 0 && arm_r >= 0)
    r.chest = lowest_common_ancestor(s, {arm_l, arm_r});
  else if (r.neck >= 0)
    r.chest = s.parents[r.neck];
  else if (r.head >= 0)
    r.chest = s.parents[r.head];
  if (r.neck < 0 && r.head >= 0 && r.chest >= 0)
    for (int j = r.head; j >= 0 && s.parents[j] != r.chest; j = s.parents[j])
      if (s.parents[j] >= 0 && s.parents[s.parents[j]] == r.chest) r.neck = s.parents[j];
}

// The pelvis: the lowest joint whose subtree holds both thighs and the chest,
// the body root's rule (body_root.h) on the joints whose rotations it carries
// (an IK rig's feet, which the body root holds too, hang elsewhere); the
// spine runs from it to the chest.
void pelvis_and_spine(const Skeleton& s, RoleMap& r) {
  if (r.pelvis < 0)
    r.pelvis = lowest_common_ancestor(s, {r.sides[0].upper_leg, r.sides[1].upper_leg, r.chest});
  r.spine.clear();
  if (r.chest < 0 || r.pelvis < 0 || !s.descends_from(r.chest, r.pelvis)) return;
  for (int j = s.parents[r.chest]; j != r.pelvis; j = s.parents[j])
    r.spine.insert(r.spine.begin(), j);
}

int& limb_field(LimbRoles& l, const std::string& role) {
  static const std::pair<const char*, int LimbRoles::*> fields[] = {
      {"clavicle", &LimbRoles::clavicle},   {"shoulder", &LimbRoles::shoulder},
      {"elbow", &LimbRoles::elbow},         {"wrist", &LimbRoles::wrist},
      {"upper_leg", &LimbRoles::upper_leg}, {"knee", &LimbRoles::knee},
      {"ankle", &LimbRoles::ankle},         {"toe", &LimbRoles::toe}};
  for (const auto& [name, field] : fields)
    if (role == name) return l.*field;
  throw std::invalid_argument(role);
}

constexpr const char* kLimbRoles[] = {"clavicle",  "shoulder", "elbow", "wrist",
                                      "upper_leg", "knee",     "ankle", "toe"};
constexpr const char* kSides[] = {"left_", "right_"};

int* role_slot(RoleMap& r, const std::string& role) {
  if (role == "pelvis") return &r.pelvis;
  if (role == "chest") return &r.chest;
  if (role == "neck") return &r.neck;
  if (role == "head") return &r.head;
  for (int side = 0; side < 2; ++side)
    if (role.starts_with(kSides[side])) {
      const std::string limb = role.substr(std::string(kSides[side]).size());
      for (const char* l : kLimbRoles)
        if (limb == l) return &limb_field(r.sides[side], limb);
    }
  return nullptr;
}

}  // namespace

const std::vector<std::string>& role_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n{"pelvis", "spine", "chest", "neck", "head"};
    for (const char* side : kSides)
      for (const char* limb : kLimbRoles) n.push_back(std::string(side) + limb);
    return n;
  }();
  return names;
}

std::vector<std::pair<std::string, int>> RoleMap::entries() const {
  std::vector<std::pair<std::string, int>> out;
  RoleMap& self = const_cast<RoleMap&>(*this);
  for (const std::string& role : role_names()) {
    if (role == "spine") {
      for (size_t k = 0; k < spine.size(); ++k)
        out.emplace_back("spine_" + std::to_string(k + 1), spine[k]);
      continue;
    }
    if (const int j = *role_slot(self, role); j >= 0) out.emplace_back(role, j);
  }
  return out;
}

int RoleMap::joint(const std::string& role) const {
  for (const auto& [name, j] : entries())
    if (name == role) return j;
  return -1;
}

bool RoleMap::has_legs() const {
  for (const LimbRoles& s : sides)
    if (s.upper_leg < 0 || s.knee < 0 || s.ankle < 0) return false;
  return pelvis >= 0;
}

RoleMap find_roles(const Skeleton& skeleton, std::span<const Eigen::Vector3f> standing) {
  RoleMap r;
  std::vector<int> left, right;
  for (const auto& [l, rr] : left_right_pairs(skeleton)) {
    left.push_back(l);
    right.push_back(rr);
  }
  r.sides[0] = limb_roles_by_name(skeleton, left);
  r.sides[1] = limb_roles_by_name(skeleton, right);
  center_by_name(skeleton, r);
  pelvis_and_spine(skeleton, r);
  r.method = "names";
  const bool posed = static_cast<int>(standing.size()) == skeleton.joint_count();
  if (!r.has_legs() && posed) {
    Found h;
    if (legs_by_hierarchy(skeleton, standing, h)) {
      upper_body_by_hierarchy(skeleton, standing, h);
      r = h;
      r.method = "hierarchy";
    }
  }
  pelvis_and_spine(skeleton, r);
  return r;
}

void override_roles(RoleMap& roles, const Skeleton& skeleton, const std::string& override_json,
                    const std::string& origin) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(override_json);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(origin + ": not JSON: " + e.what());
  }
  if (!j.is_object()) throw std::invalid_argument(origin + ": expected an object of roles");
  const auto joint_of = [&](const nlohmann::json& v, const std::string& where) {
    if (v.is_null()) return -1;
    if (!v.is_string())
      throw std::invalid_argument(origin + ": " + where + ": expected a joint name or null");
    const int k = skeleton.find(v.get<std::string>());
    if (k < 0)
      throw std::invalid_argument(origin + ": " + where + ": the skeleton has no joint '" +
                                  v.get<std::string>() + "'");
    return k;
  };
  for (const auto& [role, value] : j.items()) {
    if (role == "spine") {
      if (!value.is_array())
        throw std::invalid_argument(origin + ": spine: expected a list of joints");
      roles.spine.clear();
      for (const auto& v : value) roles.spine.push_back(joint_of(v, "spine"));
      continue;
    }
    int* slot = role_slot(roles, role);
    if (!slot) {
      std::string known;
      for (const std::string& n : role_names()) known += (known.empty() ? "" : ", ") + n;
      throw std::invalid_argument(origin + ": unknown role '" + role + "' (roles: " + known + ")");
    }
    *slot = joint_of(value, role);
  }
  roles.method += " and override";
}

std::string roles_json(const RoleMap& roles, const Skeleton& skeleton) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  RoleMap& r = const_cast<RoleMap&>(roles);
  for (const std::string& role : role_names()) {
    if (role == "spine") {
      nlohmann::ordered_json list = nlohmann::ordered_json::array();
      for (int k : roles.spine) list.push_back(skeleton.names[k]);
      j["spine"] = list;
      continue;
    }
    const int k = *role_slot(r, role);
    j[role] = k >= 0 ? nlohmann::ordered_json(skeleton.names[k]) : nlohmann::ordered_json();
  }
  return j.dump();
}

}  // namespace penmime
