#include "penmime/pipeline/retarget.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "penmime/forward_kinematics.h"
#include "penmime/leg_ik.h"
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

int contact_joint(const Leg& leg) {
  return leg.toe >= 0 ? leg.toe : leg.ankle;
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
    if (!p.detached_ankle[side]) continue;
    const Leg& leg = p.legs[side];
    place(p.skeleton, leg.ankle, world[leg.knee] * p.ankle_in_knee[side], pose, world);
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
  // The toe sits below the ankle as the standing base pose has it, so that
  // a flat foot is planted at heel and toe alike.
  p.planted_ankle = percentile(ankle, 0.05);
  fk(p.skeleton, p.base, world);
  float drop = 0;
  for (const Leg& leg : p.legs)
    drop += 0.5f * (at(world, leg.ankle).y() - at(world, contact_joint(leg)).y());
  p.planted_contact = p.planted_ankle - drop;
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

int pivot_joint(const Leg& leg, Pivot pivot) {
  return pivot == Pivot::toe ? contact_joint(leg) : leg.ankle;
}

Pivot pivot_of(const Transforms& world, const Leg& leg, const RetargetProfile& p) {
  const float heel = at(world, leg.ankle).y() - p.planted_ankle;
  const float toe = at(world, contact_joint(leg)).y() - p.planted_contact;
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

// A foot's correction of the IK goal, carried from frame to frame.
struct FootState {
  Eigen::Vector3f offset = Eigen::Vector3f::Zero();
  Pivot pivot = Pivot::none;
  Eigen::Vector3f target_point, source_point;
};

// How long a foot's correction takes to fade once the foot lifts.
constexpr double kFadeSeconds = 0.15;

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
    p.detached_ankle[side] = !descends_from(p.skeleton, l.ankle, l.knee);
  }
  {
    // An IK rig's ankle, as the clip's first frame has it relative to the knee.
    Pose pose;
    pose.resize(clip.joint_count(), clip.has_scales());
    frame_pose(clip, 0, pose);
    Transforms world;
    fk(clip.skeleton, pose, world);
    p.ankle_in_knee.resize(2);
    for (int side = 0; side < 2; ++side)
      p.ankle_in_knee[side] = world[p.legs[side].knee].inverse() * at(world, p.legs[side].ankle);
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

Clip retarget_clip(const Clip& source, const RetargetProfile& from, const RetargetProfile& to,
                   bool keep_contacts) {
  const Skeleton& ts = to.skeleton;
  Clip out;
  out.name = source.name;
  out.skeleton = ts;
  out.frame_time = source.frame_time;
  out.allocate(source.frame_count, !to.base.scales.empty());
  const float ratio = to.leg_length / from.leg_length;
  std::vector<int> partner(ts.joint_count(), -1);
  for (const auto& [t, s] : mapped_joints(to.roles, from.roles)) partner[t] = s;
  std::array<std::vector<int>, 2> below_hip;
  for (int side = 0; side < 2; ++side) below_hip[side] = descendants(ts, to.legs[side].hip);

  const std::array<std::vector<bool>, 2> planted = planted_frames(source, from);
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
    place(ts, to.roles.pelvis, ratio * at(sw, from.roles.pelvis), tp, tw);
    fk(ts, tp, tw);
    attach_ankles(to, tp, tw);

    const Eigen::Quaternionf turn =
        tq[to.roles.pelvis] * to.reference_world[to.roles.pelvis].conjugate();
    Eigen::Vector3f facing = turn * Eigen::Vector3f::UnitZ();
    facing.y() = 0;
    const Eigen::Vector3f bend = facing.normalized().cross(Eigen::Vector3f::UnitY());
    for (int side = 0; side < 2; ++side) {
      const Leg& leg = to.legs[side];
      const Eigen::Vector3f a = at(sw, from.legs[side].ankle);
      Eigen::Vector3f goal = ratio * a;
      goal.y() = ratio * (a.y() - from.planted_ankle) + to.planted_ankle;
      FootState& foot = feet[side];
      const Eigen::Quaternionf ankle = tp.rotations[leg.ankle];
      const auto solve = [&](const Eigen::Vector3f& target) {
        solve_leg_ik(ts, leg, below_hip[side], target, bend, tp, tw);
        if (to.detached_ankle[side]) {  // its world rotation does not hang on the hip and knee
          tp.rotations[leg.ankle] = ankle;
          fk(ts, tp, tw);
          attach_ankles(to, tp, tw);
        }
      };
      solve(goal + foot.offset);
      if (!keep_contacts || !planted[side][f]) {
        foot.pivot = Pivot::none;
        foot.offset *= std::max(0.0f, 1.0f - float(source.frame_time / kFadeSeconds));
        continue;
      }
      // The planted point of the source's foot (heel or toe) is where the
      // target's must be: at its scaled height, and moving only as far as the
      // source's (scaled) since the last frame.
      const Pivot pivot = pivot_of(sw, from.legs[side], from);
      const int sj = pivot_joint(from.legs[side], pivot), tj = pivot_joint(leg, pivot);
      const Eigen::Vector3f source_point = at(sw, sj), now = at(tw, tj);
      Eigen::Vector3f wanted = now;
      if (foot.pivot == pivot)
        wanted = foot.target_point + ratio * (source_point - foot.source_point);
      wanted.y() =
          planted_height(to, pivot) + ratio * (source_point.y() - planted_height(from, pivot));
      foot.offset += wanted - now;
      solve(goal + foot.offset);
      foot.pivot = pivot;
      foot.target_point = wanted;
      foot.source_point = source_point;
    }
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
    if (descends_from(p.skeleton, j, p.roles.pelvis)) out.emplace_back(p.skeleton.parents[j], j);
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
      const Pivot pivot = pivot_of(source[f], ps.legs[side], ps);
      const int j = pivot_joint(p.legs[side], pivot);
      const float source_height =
          at(source[f], pivot_joint(ps.legs[side], pivot)).y() - planted_height(ps, pivot);
      if (source_height <= 0.01f) {
        ++c.planted_frames;
        c.height_max = std::max(c.height_max,
                                100.0 * std::abs(at(frames[f], j).y() - planted_height(p, pivot)));
      }
      if (pivot == last) {
        const Eigen::Vector3f d = at(frames[f], j) - at(frames[f - 1], j);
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
                                 const RetargetProfile& from, const RetargetProfile& to) {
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
    const double hs = at(sf[f], from.roles.pelvis).y(), ht = at(tf[f], to.roles.pelvis).y();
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
