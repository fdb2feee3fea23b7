#include "penmime/pipeline/retarget.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "penmime/forward_kinematics.h"
#include "penmime/leg_ik.h"
#include "penmime/pipeline/body_root.h"
#include "penmime/pipeline/foot_contacts.h"

namespace penmime {
namespace {

using Quats = std::vector<Eigen::Quaternionf>;
using Transforms = std::vector<Eigen::Affine3f>;

// World rotations, scale left out: the frames a joint's rotation is carried in.
Quats world_rotations(const Skeleton& s, const Pose& pose) {
  Quats q(s.joint_count());
  for (int j = 0; j < s.joint_count(); ++j)
    q[j] = s.parents[j] < 0 ? pose.rotations[j] : q[s.parents[j]] * pose.rotations[j];
  return q;
}

void fk(const Skeleton& s, const Pose& pose, Transforms& world) {
  world.resize(s.joint_count());
  forward_kinematics(s, pose, Eigen::Affine3f::Identity(), world);
}

Eigen::Vector3f at(const Transforms& world, int j) {
  return world[j].translation();
}

// The toe's End Site when it has a length: the tip, the last point to leave the ground.
int toe_tip(const Skeleton& s, int toe) {
  if (toe < 0) return -1;
  const int end = s.find(s.names[toe] + "_end");
  return end >= 0 && s.parents[end] == toe && s.rest_offsets[end].norm() > 1e-6f ? end : toe;
}

// The point of foot `side` that leaves the ground last: the toe tip, or
// for a foot without toes its ankle's point profile.toe_in_ankle.
Eigen::Vector3f contact_point(const Transforms& world, const RetargetProfile& p, int side) {
  const Leg& leg = p.legs[side];
  return leg.toe >= 0 ? at(world, leg.toe)
                      : Eigen::Vector3f(world[leg.ankle] * p.toe_in_ankle[side]);
}

// Sets `joint`'s local translation so that it sits at world point `p`.
void place(const Skeleton& s, int joint, const Eigen::Vector3f& p, Pose& pose,
           const Transforms& world) {
  const int parent = s.parents[joint];
  pose.translations[joint] = parent < 0 ? p : Eigen::Vector3f(world[parent].inverse() * p);
}

// An IK rig's foot hangs elsewhere in the hierarchy: put it at the end of the shin.
void attach_ankles(const RetargetProfile& p, Pose& pose, Transforms& world) {
  bool moved = false;
  for (int side = 0; side < 2; ++side) {
    const LegChain& chain = p.chains[side];
    if (!chain.ankle_in_knee) continue;
    place(p.skeleton, chain.leg.ankle, shin_end(chain, world), pose, world);
    moved = true;
  }
  if (moved) fk(p.skeleton, pose, world);
}

// Gives `joint` the world rotation `q` (its parent's world rotation in `world_q`).
void set_world_rotation(const Skeleton& s, int joint, const Eigen::Quaternionf& q,
                        const Quats& world_q, Pose& pose) {
  const int parent = s.parents[joint];
  pose.rotations[joint] =
      (parent < 0 ? q : Eigen::Quaternionf(world_q[parent].conjugate() * q)).normalized();
}

// How standing a pose is: legs straight, feet level, head above the pelvis
// above the feet; -1 when not upright.
float standing_score(const RetargetProfile& p, const Transforms& world) {
  float straight = 1, legs = 0, ankles = 0;
  for (const Leg& leg : p.legs) {
    const float thigh = (at(world, leg.hip) - at(world, leg.knee)).norm();
    const float shin = (at(world, leg.knee) - at(world, leg.ankle)).norm();
    straight = std::min(straight, (at(world, leg.hip) - at(world, leg.ankle)).norm() /
                                      std::max(thigh + shin, 1e-6f));
    legs += 0.5f * (thigh + shin);
    ankles += 0.5f * at(world, leg.ankle).y();
  }
  const float pelvis = at(world, p.roles.pelvis).y();
  const int top = p.roles.head >= 0 ? p.roles.head : p.roles.chest;
  const bool upright =
      pelvis - ankles > 0.6f * legs && (top < 0 || at(world, top).y() - pelvis > 0.2f * legs);
  if (!upright) return -1;
  const float level = std::abs(at(world, p.legs[0].ankle).y() - at(world, p.legs[1].ankle).y());
  return straight - level / legs;
}

// The rest pose if it stands, else the clip's most standing frame.
void choose_base(const Clip& clip, RetargetProfile& p) {
  Pose pose;
  pose.resize(clip.joint_count(), clip.has_scales());
  Transforms world;
  frame_pose(clip, 0, pose);
  std::fill(pose.rotations.begin(), pose.rotations.end(), Eigen::Quaternionf::Identity());
  fk(clip.skeleton, pose, world);
  attach_ankles(p, pose, world);
  float best = standing_score(p, world);
  p.base = pose;
  p.base_source = "rest pose";
  const int step = std::max(1, clip.frame_count / 48);
  for (int f = 0; f < clip.frame_count; f += step) {
    frame_pose(clip, f, pose);
    fk(clip.skeleton, pose, world);
    attach_ankles(p, pose, world);                         // as every retargeted frame has them
    const float score = standing_score(p, world) - 1e-3f;  // the rest pose wins a tie
    if (score > best) {
      best = score;
      p.base = pose;
      p.base_source = "frame " + std::to_string(f) + " of " + clip.name;
    }
  }
}

struct Swing {
  int joint, end;
  Eigen::Vector3f direction;  // zero: the bone's own standing direction, its yaw taken out
};

// Canonical directions: spine, neck up; arms out to their side (the left is
// +X); legs down; feet forward, keeping their pitch.
std::vector<Swing> canonical_swings(const RoleMap& r) {
  std::vector<Swing> out;
  std::vector<int> trunk{r.pelvis};
  trunk.insert(trunk.end(), r.spine.begin(), r.spine.end());
  for (int j : {r.chest, r.neck, r.head})
    if (j >= 0) trunk.push_back(j);
  for (size_t k = 0; k + 1 < trunk.size(); ++k)
    out.push_back({trunk[k], trunk[k + 1], Eigen::Vector3f::UnitY()});
  for (int side = 0; side < 2; ++side) {
    const LimbRoles& l = r.sides[side];
    const Eigen::Vector3f out_x = Eigen::Vector3f::UnitX() * (side == 0 ? 1.0f : -1.0f);
    const int arm[] = {l.clavicle, l.shoulder, l.elbow, l.wrist};
    for (int k = 0; k < 3; ++k)
      if (arm[k] >= 0 && arm[k + 1] >= 0) out.push_back({arm[k], arm[k + 1], out_x});
    if (l.knee >= 0) out.push_back({l.upper_leg, l.knee, -Eigen::Vector3f::UnitY()});
    if (l.ankle >= 0) out.push_back({l.knee, l.ankle, -Eigen::Vector3f::UnitY()});
    if (l.toe >= 0) out.push_back({l.ankle, l.toe, Eigen::Vector3f::Zero()});
  }
  return out;
}

// The base pose turned to face +Z, each mapped bone swung onto its canonical direction.
void make_reference(RetargetProfile& p) {
  const Skeleton& s = p.skeleton;
  Pose pose = p.base;
  Transforms world;
  fk(s, pose, world);
  Eigen::Vector3f lateral = Eigen::Vector3f::Zero();
  for (int k : {0, 1}) {
    const float sign = k == 0 ? 1.0f : -1.0f;
    lateral += sign * (at(world, p.roles.sides[k].upper_leg) - at(world, p.roles.pelvis));
  }
  Eigen::Vector3f facing = lateral.cross(Eigen::Vector3f::UnitY());
  facing.y() = 0;
  if (facing.norm() > 1e-6f) {
    const Eigen::Quaternionf turn =
        Eigen::Quaternionf::FromTwoVectors(facing.normalized(), Eigen::Vector3f::UnitZ());
    pose.rotations[0] = (turn * pose.rotations[0]).normalized();
    pose.translations[0] = turn * pose.translations[0];
  }
  std::vector<Swing> swings = canonical_swings(p.roles);
  // A foot keeps the pitch it has standing, before the legs above it are straightened.
  fk(s, pose, world);
  for (Swing& w : swings)
    if (w.direction.isZero()) {
      const Eigen::Vector3f bone = at(world, w.end) - at(world, w.joint);
      w.direction = Eigen::Vector3f(0, bone.y(), std::hypot(bone.x(), bone.z()));
    }
  for (const Swing& w : swings) {
    fk(s, pose, world);
    attach_ankles(p, pose, world);
    const Eigen::Vector3f bone = at(world, w.end) - at(world, w.joint);
    if (bone.norm() < 1e-6f || w.direction.norm() < 1e-6f) continue;
    const Eigen::Vector3f d = w.direction;
    const Quats q = world_rotations(s, pose);
    const Eigen::Quaternionf swing = Eigen::Quaternionf::FromTwoVectors(bone, d);
    set_world_rotation(s, w.joint, swing * q[w.joint], q, pose);
  }
  fk(s, pose, world);
  attach_ankles(p, pose, world);
  p.reference = pose;
  p.reference_world = world_rotations(s, pose);
  p.leg_length = 0;
  for (const Leg& leg : p.legs)
    p.leg_length += 0.5f * ((at(world, leg.hip) - at(world, leg.knee)).norm() +
                            (at(world, leg.knee) - at(world, leg.ankle)).norm());
}

float percentile(std::vector<float> v, double q) {
  if (v.empty()) return 0;
  const auto k = static_cast<size_t>(q * (v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

// The toe sits below the ankle as the standing base pose has it, so that
// a flat foot is planted at heel and toe alike.
void find_planted_contact(RetargetProfile& p) {
  Transforms world;
  fk(p.skeleton, p.base, world);
  float drop = 0;
  for (int side = 0; side < 2; ++side)
    drop += 0.5f * (at(world, p.legs[side].ankle).y() - contact_point(world, p, side).y());
  p.planted_contact = p.planted_ankle - drop;
}

void measure_planted_heights(const Clip& clip, RetargetProfile& p) {
  Pose pose;
  pose.resize(clip.joint_count(), clip.has_scales());
  Transforms world;
  std::vector<float> ankle;
  for (int f = 0; f < clip.frame_count; ++f) {
    frame_pose(clip, f, pose);
    fk(clip.skeleton, pose, world);
    for (const Leg& leg : p.legs) ankle.push_back(at(world, leg.ankle).y());
  }
  p.planted_ankle = percentile(ankle, 0.05);
  find_planted_contact(p);
}

// The ground length of the feet, ankle to toe tip in the reference pose
// (zero for feet without toes).
float foot_length(const RetargetProfile& p) {
  Transforms world;
  fk(p.skeleton, p.reference, world);
  float length = 0;
  for (int side = 0; side < 2; ++side) {
    const Eigen::Vector3f foot = contact_point(world, p, side) - at(world, p.legs[side].ankle);
    length += 0.5f * std::hypot(foot.x(), foot.z());
  }
  return length;
}

// `to` with a toe for each foot that has none (the robot's): level with its
// ankle in the reference pose, straight ahead, as far as the source's toes
// are from its ankles, scaled. A foot that rolls onto its toes in the source
// then rolls about that point, its ankle rising with the source's.
RetargetProfile with_toes_of(RetargetProfile to, const RetargetProfile& from) {
  const float length = to.leg_length / from.leg_length * foot_length(from);
  for (int side = 0; side < 2; ++side)
    if (to.legs[side].toe < 0)
      to.toe_in_ankle[side] =
          to.reference_world[to.legs[side].ankle].conjugate() * Eigen::Vector3f(0, 0, length);
  find_planted_contact(to);
  return to;
}

// Spine joint k of n on the chain pelvis (0) .. chest (n + 1) of the other map.
int spine_partner(const RoleMap& from, size_t k, size_t n) {
  std::vector<int> chain{from.pelvis};
  chain.insert(chain.end(), from.spine.begin(), from.spine.end());
  chain.push_back(from.chest);
  const double x = double(k + 1) / double(n + 1) * double(from.spine.size() + 1);
  const int i = std::clamp(static_cast<int>(std::ceil(x - 0.5)), 0, int(chain.size()) - 1);
  return chain[i];
}

constexpr float kClearlyUp = 0.005f;  // metres

// Which point of a planted foot carries it: the heel (ankle) or the toe,
// whichever is nearer its planted height.
enum class Pivot { none, ankle, toe };

float planted_height(const RetargetProfile& p, Pivot pivot) {
  return pivot == Pivot::toe ? p.planted_contact : p.planted_ankle;
}

Eigen::Vector3f pivot_point(const Transforms& world, const RetargetProfile& p, int side,
                            Pivot pivot) {
  return pivot == Pivot::toe ? contact_point(world, p, side) : at(world, p.legs[side].ankle);
}

Pivot pivot_of(const Transforms& world, const RetargetProfile& p, int side) {
  const float heel = at(world, p.legs[side].ankle).y() - p.planted_ankle;
  const float toe = contact_point(world, p, side).y() - p.planted_contact;
  // Flat on the ground, the heel: the toe carries the foot only once the heel is clearly up.
  return toe + kClearlyUp < heel ? Pivot::toe : Pivot::ankle;
}

// Per foot, the frames in which the source's foot is planted.
std::array<std::vector<bool>, 2> planted_frames(const Clip& clip, const RetargetProfile& p) {
  std::array<std::vector<bool>, 2> out;
  for (auto& v : out) v.assign(clip.frame_count, false);
  for (const FootContact& c : detect_foot_contacts(clip, p.legs))
    for (int f = c.first_frame; f <= c.last_frame; ++f) out[static_cast<int>(c.foot)][f] = true;
  return out;
}

Eigen::Vector3f hip_centre(const Transforms& world, const RetargetProfile& p) {
  return 0.5f * (at(world, p.legs[0].hip) + at(world, p.legs[1].hip));
}

// A point of the source's figure on the target's: scaled by the leg ratio,
// its height measured from the planted ankles of each.
Eigen::Vector3f scaled(const Eigen::Vector3f& source, const RetargetProfile& from,
                       const RetargetProfile& to, float ratio) {
  Eigen::Vector3f out = ratio * source;
  out.y() = ratio * (source.y() - from.planted_ankle) + to.planted_ankle;
  return out;
}

// A foot's correction of the IK goal, carried from frame to frame.
struct FootState {
  Eigen::Vector3f offset = Eigen::Vector3f::Zero();
  Pivot pivot = Pivot::none;
  Eigen::Vector3f target_point, source_point;
};

// How long a foot's correction takes to fade once the foot lifts.
constexpr double kFadeSeconds = 0.15;

// The most the pelvis comes down for the planted feet, per leg length.
constexpr float kMostDrop = 0.1f;

// How far `leg`'s hip must come straight down for the ankle to reach `goal`
// (a leg just short of straight, as far as the IK bends it); 0 when it does.
float drop_to_reach(const Transforms& world, const Leg& leg, const Eigen::Vector3f& goal) {
  const Eigen::Vector3f hip = at(world, leg.hip), knee = at(world, leg.knee);
  const float reach = (1 - 1e-3f) * ((knee - hip).norm() + (at(world, leg.ankle) - knee).norm());
  const Eigen::Vector3f v = hip - goal;
  const float across = std::hypot(v.x(), v.z());
  if (across >= reach) return v.y();
  return std::max(0.0f, v.y() - std::sqrt(reach * reach - across * across));
}

}  // namespace

RetargetProfile make_profile(const Clip& clip, const std::string& override_json,
                             const std::string& origin) {
  if (clip.frame_count < 1) throw std::invalid_argument("clip '" + clip.name + "' has no frames");
  RetargetProfile p;
  p.skeleton = clip.skeleton;
  {
    Pose pose;
    pose.resize(clip.joint_count(), clip.has_scales());
    frame_pose(clip, 0, pose);
    Transforms world;
    fk(clip.skeleton, pose, world);
    std::vector<Eigen::Vector3f> standing;
    for (const auto& m : world) standing.push_back(m.translation());
    p.roles = find_roles(clip.skeleton, standing);
  }
  if (!override_json.empty()) override_roles(p.roles, clip.skeleton, override_json, origin);
  if (!p.roles.has_legs() || p.roles.chest < 0)
    throw std::invalid_argument(
        "cannot find the pelvis, chest and legs of the skeleton of '" + clip.name +
        "' by names or hierarchy; give them in a map (see penmime inspect FILE --roles)");
  for (int side = 0; side < 2; ++side) {
    const LimbRoles& l = p.roles.sides[side];
    p.legs[side] = Leg{l.upper_leg, l.knee, l.ankle, toe_tip(p.skeleton, l.toe)};
  }
  {
    // An IK rig's ankle sits on the shin as the clip's first frame has it.
    Pose pose;
    pose.resize(clip.joint_count(), clip.has_scales());
    frame_pose(clip, 0, pose);
    Transforms world;
    fk(clip.skeleton, pose, world);
    for (int side = 0; side < 2; ++side) {
      std::optional<LegChain> chain = leg_chain(p.skeleton, p.legs[side], world);
      if (!chain)
        throw std::invalid_argument("the " + std::string(side ? "right" : "left") + " ankle of '" +
                                    clip.name +
                                    "' hangs below the hip but not below the knee: the leg "
                                    "cannot be bent to place it");
      p.chains[side] = std::move(*chain);
    }
  }
  choose_base(clip, p);
  make_reference(p);
  measure_planted_heights(clip, p);
  return p;
}

std::vector<std::pair<int, int>> mapped_joints(const RoleMap& to, const RoleMap& from) {
  std::vector<std::pair<int, int>> out;
  for (const auto& [role, j] : to.entries()) {
    if (role.starts_with("spine_")) continue;
    if (const int k = from.joint(role); k >= 0) out.emplace_back(j, k);
  }
  for (size_t k = 0; k < to.spine.size(); ++k)
    out.emplace_back(to.spine[k], spine_partner(from, k, to.spine.size()));
  return out;
}

namespace {

// Where the ankle of a straight leg can be with its toe tip at `toe`: the
// point of the circle where the sphere the leg reaches meets the sphere of the
// foot's length about the toe nearest `near`; as near the toe as it gets
// when they do not meet; none when the toe is too near the hip.
std::optional<Eigen::Vector3f> ankle_on_toe(const Transforms& world, const RetargetProfile& p,
                                            int side, const Eigen::Vector3f& toe,
                                            const Eigen::Vector3f& near) {
  const Leg& leg = p.legs[side];
  const Eigen::Vector3f hip = at(world, leg.hip), knee = at(world, leg.knee),
                        ankle = at(world, leg.ankle);
  const float reach = (1 - 1e-3f) * ((knee - hip).norm() + (ankle - knee).norm());
  const float foot = (contact_point(world, p, side) - ankle).norm();
  const Eigen::Vector3f axis = toe - hip;
  const float d = axis.norm();
  if (d < 1e-6f || d < std::abs(reach - foot)) return std::nullopt;
  if (d >= reach + foot) return hip + reach * axis / d;  // leg and foot in line, toward the toe
  const Eigen::Vector3f n = axis / d;
  const float a = (reach * reach - foot * foot + d * d) / (2 * d);
  const Eigen::Vector3f centre = hip + a * n;
  Eigen::Vector3f out = near - centre;
  out -= out.dot(n) * n;
  if (out.norm() < 1e-6f) return std::nullopt;
  return centre + std::sqrt(std::max(0.0f, reach * reach - a * a)) * out.normalized();
}

// Turns foot `side` about its ankle until its toe tip points at `toe`.
void turn_foot_onto(const Skeleton& s, const RetargetProfile& p, int side,
                    const Eigen::Vector3f& toe, Pose& pose, Transforms& world) {
  const int ankle = p.legs[side].ankle, parent = s.parents[ankle];
  const Eigen::Vector3f a = at(world, ankle);
  const Eigen::Quaternionf swing =
      Eigen::Quaternionf::FromTwoVectors(contact_point(world, p, side) - a, toe - a);
  const Eigen::Quaternionf now(world[ankle].linear());
  const Eigen::Quaternionf above =
      parent < 0 ? Eigen::Quaternionf::Identity() : Eigen::Quaternionf(world[parent].linear());
  pose.rotations[ankle] = (above.conjugate() * swing * now).normalized();
  fk(s, pose, world);
  attach_ankles(p, pose, world);
}

// What the legs of every frame are solved with.
struct Legs {
  const RetargetProfile &from, &to;
  float ratio;
  float fade;  // the share of a lifted foot's correction left after a frame
};

// Puts the target's ankles where the source's are, through the leg IK;
// `planted` feet (as the source's are in this frame) keep their heel or toe
// where the source's stays. Returns how far the pelvis must come down for the
// planted legs to reach their goals (0: they do).
float solve_legs(const Legs& legs, const Transforms& sw, const std::array<bool, 2>& planted,
                 const Eigen::Vector3f& bend, std::array<FootState, 2>& feet, Pose& tp,
                 Transforms& tw) {
  const RetargetProfile &from = legs.from, &to = legs.to;
  const Skeleton& ts = to.skeleton;
  float drop = 0;
  for (int side = 0; side < 2; ++side) {
    const Leg& leg = to.legs[side];
    // The ankle where the source's is from its own hip, scaled (hips far
    // apart, like the robot's, keep their feet under them), at the scaled
    // height above the ground.
    const Leg& source_leg = from.legs[side];
    Eigen::Vector3f goal =
        at(tw, leg.hip) + legs.ratio * (at(sw, source_leg.ankle) - at(sw, source_leg.hip));
    goal.y() = scaled(at(sw, source_leg.ankle), from, to, legs.ratio).y();
    FootState& foot = feet[side];
    const auto solve = [&](const Eigen::Vector3f& target) {
      solve_leg_ik(ts, to.chains[side], target, bend, tp, tw);
    };
    solve(goal + foot.offset);
    if (!planted[side]) {
      foot.pivot = Pivot::none;
      foot.offset *= legs.fade;
      continue;
    }
    // The planted point of the source's foot (heel or toe) is where the
    // target's must be: at its scaled height, and moving only as far as the
    // source's (scaled) since the last frame.
    const Pivot pivot = pivot_of(sw, from, side);
    const Eigen::Vector3f source_point = pivot_point(sw, from, side, pivot),
                          now = pivot_point(tw, to, side, pivot);
    Eigen::Vector3f wanted = now;
    if (foot.pivot == pivot)
      wanted = foot.target_point + legs.ratio * (source_point - foot.source_point);
    wanted.y() =
        planted_height(to, pivot) + legs.ratio * (source_point.y() - planted_height(from, pivot));
    foot.offset += wanted - now;
    solve(goal + foot.offset);
    if (pivot == Pivot::toe && drop_to_reach(tw, leg, goal + foot.offset) > 0) {
      // The leg cannot reach the ankle the toe wants at the source's foot
      // angle (another foot shape): the foot rises further onto its toe.
      if (const std::optional<Eigen::Vector3f> ankle_at =
              ankle_on_toe(tw, to, side, wanted, goal + foot.offset)) {
        solve(*ankle_at);
        turn_foot_onto(ts, to, side, wanted, tp, tw);
        foot.offset = *ankle_at - goal;
      }
    }
    foot.pivot = pivot;
    foot.target_point = wanted;
    foot.source_point = source_point;
    // A toe out of reach follows the leg (it leaves the ground a frame early,
    // as the source's push-off ends); a heel out of reach brings the pelvis down.
    if (pivot == Pivot::ankle) drop = std::max(drop, drop_to_reach(tw, leg, goal + foot.offset));
  }
  return std::min(drop, kMostDrop * to.leg_length);
}

// An IK rig's body root (the robot's Bone, holding its pelvis Body, its
// detached feet and the spine) above the pelvis; -1 when the body root is the
// pelvis (every ordinary skeleton) or not above it: nothing to carry.
int carrying_root(const RetargetProfile& p) {
  const int root = find_body_root(p.skeleton).joint;
  return root != p.roles.pelvis && p.skeleton.descends_from(p.roles.pelvis, root) ? root : -1;
}

// The character frame is read from the body root: it takes the figure's
// heading (the pelvis's yaw from the reference, which faces +Z) and travel
// (straight under the point between the hips, which goes where the source's
// does, scaled), at its own height in the base pose. Its `carried` children
// (the pelvis's branch, the detached feet) are set back where they were, so
// those joints keep their world place: the pelvis its height, tilt and sway,
// the feet where the IK planted them. Its other children (the robot's knee
// pole targets) keep their base pose under it, turning with the figure.
void carry_on_body_root(const RetargetProfile& p, int root, float root_height,
                        const std::vector<bool>& carried, const Eigen::Vector3f& facing, Pose& pose,
                        Transforms& world) {
  const Skeleton& s = p.skeleton;
  if (facing.norm() < 1e-6f) return;
  const Eigen::Quaternionf heading(
      Eigen::AngleAxisf(std::atan2(facing.x(), facing.z()), Eigen::Vector3f::UnitY()));
  Eigen::Vector3f position = hip_centre(world, p);
  position.y() = root_height;
  const Transforms before = world;
  const Quats before_q = world_rotations(s, pose);
  const Eigen::Quaternionf root_q = (heading * p.reference_world[root]).normalized();
  set_world_rotation(s, root, root_q, before_q, pose);
  place(s, root, position, pose, world);
  fk(s, pose, world);
  for (int j = 0; j < s.joint_count(); ++j) {
    if (s.parents[j] != root || !carried[j]) continue;
    pose.rotations[j] = (root_q.conjugate() * before_q[j]).normalized();
    pose.translations[j] = world[root].inverse() * at(before, j);
  }
  fk(s, pose, world);
}

}  // namespace

Clip retarget_clip(const Clip& source, const RetargetProfile& from, const RetargetProfile& target,
                   bool keep_contacts) {
  const RetargetProfile to = with_toes_of(target, from);
  const Skeleton& ts = to.skeleton;
  Clip out;
  out.name = source.name;
  out.skeleton = ts;
  out.frame_time = source.frame_time;
  out.allocate(source.frame_count, !to.base.scales.empty());
  Legs legs{from, to, to.leg_length / from.leg_length,
            std::max(0.0f, 1.0f - float(source.frame_time / kFadeSeconds))};
  std::vector<int> partner(ts.joint_count(), -1);
  for (const auto& [t, s] : mapped_joints(to.roles, from.roles)) partner[t] = s;

  const std::array<std::vector<bool>, 2> planted = planted_frames(source, from);
  const int body_root = carrying_root(to);
  float body_root_height = 0;
  std::vector<bool> carried(ts.joint_count(), false);
  if (body_root >= 0) {
    Transforms base;
    fk(ts, to.base, base);
    body_root_height = at(base, body_root).y();
    for (int j = 0; j < ts.joint_count(); ++j)
      for (int k : {to.roles.pelvis, to.legs[0].ankle, to.legs[1].ankle})
        carried[j] = carried[j] || j == k || ts.descends_from(k, j);
  }
  std::array<FootState, 2> feet;
  Pose sp, tp;
  sp.resize(source.joint_count(), source.has_scales());
  Transforms sw, tw;
  Quats tq(ts.joint_count());
  for (int f = 0; f < source.frame_count; ++f) {
    frame_pose(source, f, sp);
    fk(source.skeleton, sp, sw);
    const Quats sq = world_rotations(source.skeleton, sp);
    tp = to.base;
    for (int j = 0; j < ts.joint_count(); ++j) {
      const int parent = ts.parents[j];
      const Eigen::Quaternionf above = parent < 0 ? Eigen::Quaternionf::Identity() : tq[parent];
      if (partner[j] < 0) {
        tq[j] = above * tp.rotations[j];
        continue;
      }
      const int m = partner[j];
      tq[j] = (sq[m] * from.reference_world[m].conjugate() * to.reference_world[j]).normalized();
      tp.rotations[j] = (above.conjugate() * tq[j]).normalized();
    }
    fk(ts, tp, tw);
    // The legs carry the body at the hips: the point between them goes where
    // the source's does, scaled; the pelvis sits where the target's skeleton
    // has it relative to them (the robot's 10 cm above, the studio's 6 cm below).
    const Eigen::Vector3f hips = scaled(hip_centre(sw, from), from, to, legs.ratio);
    place(ts, to.roles.pelvis, at(tw, to.roles.pelvis) + hips - hip_centre(tw, to), tp, tw);
    fk(ts, tp, tw);
    attach_ankles(to, tp, tw);

    const Eigen::Quaternionf turn =
        tq[to.roles.pelvis] * to.reference_world[to.roles.pelvis].conjugate();
    Eigen::Vector3f facing = turn * Eigen::Vector3f::UnitZ();
    facing.y() = 0;
    const Eigen::Vector3f bend = facing.normalized().cross(Eigen::Vector3f::UnitY());
    const std::array<bool, 2> planted_now{keep_contacts && planted[0][f],
                                          keep_contacts && planted[1][f]};
    // A planted leg the scaled source stretches beyond the target's reach
    // (the source's pelvis rolls, and wide hips rise further) brings the
    // pelvis down until it reaches: the feet stay on the ground.
    const Pose transferred = tp;
    const std::array<FootState, 2> before = feet;
    if (const float drop = solve_legs(legs, sw, planted_now, bend, feet, tp, tw); drop > 0) {
      tp = transferred;
      feet = before;
      fk(ts, tp, tw);
      attach_ankles(to, tp, tw);
      place(ts, to.roles.pelvis, at(tw, to.roles.pelvis) - drop * Eigen::Vector3f::UnitY(), tp, tw);
      fk(ts, tp, tw);
      attach_ankles(to, tp, tw);
      solve_legs(legs, sw, planted_now, bend, feet, tp, tw);
    }
    if (body_root >= 0)
      carry_on_body_root(to, body_root, body_root_height, carried, facing, tp, tw);
    const size_t row = static_cast<size_t>(f) * ts.joint_count();
    std::copy(tp.rotations.begin(), tp.rotations.end(), out.rotations.begin() + row);
    std::copy(tp.translations.begin(), tp.translations.end(), out.translations.begin() + row);
    if (out.has_scales()) std::copy(tp.scales.begin(), tp.scales.end(), out.scales.begin() + row);
  }
  return out;
}

namespace {

std::vector<Transforms> all_frames(const Clip& clip) {
  std::vector<Transforms> out(clip.frame_count);
  Pose pose;
  pose.resize(clip.joint_count(), clip.has_scales());
  for (int f = 0; f < clip.frame_count; ++f) {
    frame_pose(clip, f, pose);
    fk(clip.skeleton, pose, out[f]);
  }
  return out;
}

// Bones whose length must never change: every one below the pelvis, and the shins.
std::vector<std::pair<int, int>> fixed_bones(const RetargetProfile& p) {
  std::vector<std::pair<int, int>> out;
  for (int j = 0; j < p.skeleton.joint_count(); ++j)
    if (p.skeleton.descends_from(j, p.roles.pelvis)) out.emplace_back(p.skeleton.parents[j], j);
  for (const Leg& leg : p.legs) out.emplace_back(leg.knee, leg.ankle);
  return out;
}

struct ContactFigures {
  double height_max = 0;
  int planted_frames = 0;
  std::vector<double> slides;
};

// Over the source's contacts, the planted point of the foot of `frames`
// (heel or toe, as the source's foot has it): its height above its planted
// height while the source's is within 1 cm of its own, and its ground path
// while it stays the planted point (a foot rolling from heel to toe does not slide).
ContactFigures contact_figures(const std::vector<Transforms>& frames, const RetargetProfile& p,
                               const std::vector<Transforms>& source, const RetargetProfile& ps,
                               const std::vector<FootContact>& contacts) {
  ContactFigures c;
  for (const FootContact& k : contacts) {
    const int side = static_cast<int>(k.foot);
    double path = 0;
    Pivot last = Pivot::none;
    for (int f = k.first_frame; f <= k.last_frame; ++f) {
      const Pivot pivot = pivot_of(source[f], ps, side);
      const Eigen::Vector3f point = pivot_point(frames[f], p, side, pivot);
      const float source_height =
          pivot_point(source[f], ps, side, pivot).y() - planted_height(ps, pivot);
      if (source_height <= 0.01f) {
        ++c.planted_frames;
        c.height_max =
            std::max(c.height_max, 100.0 * std::abs(point.y() - planted_height(p, pivot)));
      }
      if (pivot == last) {
        const Eigen::Vector3f d = point - pivot_point(frames[f - 1], p, side, pivot);
        path += std::hypot(d.x(), d.z());
      }
      last = pivot;
    }
    c.slides.push_back(100 * path);
  }
  return c;
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / v.size();
}

}  // namespace

RetargetQuality measure_retarget(const Clip& source, const Clip& result,
                                 const RetargetProfile& from, const RetargetProfile& target) {
  const RetargetProfile to = with_toes_of(target, from);
  RetargetQuality q;
  q.leg_ratio = to.leg_length / from.leg_length;
  const std::vector<Transforms> sf = all_frames(source), tf = all_frames(result);
  const std::vector<FootContact> contacts = detect_foot_contacts(source, from.legs);
  q.contacts = static_cast<int>(contacts.size());
  const ContactFigures t = contact_figures(tf, to, sf, from, contacts);
  const ContactFigures s = contact_figures(sf, from, sf, from, contacts);
  q.planted_frames = t.planted_frames;
  q.contact_height_cm_max = t.height_max;
  q.source_contact_height_cm_max = s.height_max;
  q.slide_cm_mean = mean(t.slides);
  q.slide_cm_max = t.slides.empty() ? 0 : *std::max_element(t.slides.begin(), t.slides.end());
  q.source_slide_cm_mean = mean(s.slides);

  Transforms base;
  fk(to.skeleton, to.base, base);
  const std::vector<std::pair<int, int>> bones = fixed_bones(to);
  for (const Transforms& w : tf) {
    bool changed = false;
    for (const auto& [a, b] : bones) {
      const float rest = (at(base, b) - at(base, a)).norm(), now = (at(w, b) - at(w, a)).norm();
      changed = changed || std::abs(now - rest) > 1e-4f;
    }
    q.frames_with_changed_bones += changed;
  }
  for (size_t f = 0; f < tf.size(); ++f) {
    const double hs = hip_centre(sf[f], from).y() - from.planted_ankle,
                 ht = hip_centre(tf[f], to).y() - to.planted_ankle;
    if (hs > 1e-3)
      q.pelvis_height_error_percent_max =
          std::max(q.pelvis_height_error_percent_max, 100 * std::abs(ht / (q.leg_ratio * hs) - 1));
  }
  return q;
}

double max_world_rotation_difference(const Clip& x, const Clip& y,
                                     const std::vector<std::pair<int, int>>& joints) {
  double worst = 0;
  Pose px, py;
  px.resize(x.joint_count(), x.has_scales());
  py.resize(y.joint_count(), y.has_scales());
  for (int f = 0; f < std::min(x.frame_count, y.frame_count); ++f) {
    frame_pose(x, f, px);
    frame_pose(y, f, py);
    const Quats qx = world_rotations(x.skeleton, px), qy = world_rotations(y.skeleton, py);
    for (const auto& [a, b] : joints)
      worst = std::max(worst, double(qx[a].angularDistance(qy[b])) * 180.0 / M_PI);
  }
  return worst;
}

}  // namespace penmime
