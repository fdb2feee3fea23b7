// Motions on the spot: standing (with its lean or crouch), the standing jump,
// turns and steps. The pelvis rides over a weighted point between the ankles,
// so the weight visibly moves onto the standing foot before the other lifts.

#include <cmath>

#include "penmime/pipeline/studio_animation.h"
#include "penmime/pipeline/studio_builders.h"

namespace penmime::studio {
namespace {

constexpr float kStance = 0.1f;  // ankles this far either side of the centre line

int index(Foot side) {
  return static_cast<int>(side);
}

Foot other(Foot side) {
  return side == Foot::left ? Foot::right : Foot::left;
}

Eigen::Vector2f own_spot(Foot side) {
  return {side == Foot::left ? kStance : -kStance, 0.0f};
}

// `local` turned by `yaw` degrees (DESIGN §2: positive turns left).
Eigen::Vector2f turned(const Eigen::Vector2f& local, double yaw) {
  const double a = yaw * std::acos(-1.0) / 180, c = std::cos(a), s = std::sin(a);
  return {static_cast<float>(local.x() * c + local.y() * s),
          static_cast<float>(-local.x() * s + local.y() * c)};
}

// Standing still, knees soft (2 cm short of straight), arms hanging relaxed.
BodyPose standing_body() {
  BodyPose b;
  b.pelvis = {0, kBody.hip_height - 0.02f, 0};
  for (ArmPose& arm : b.arms) arm = {0, 12, 6};
  return b;
}

// A foot that lifts and sets down between plants.
FootTrack stepping_track(Foot side, double lift) {
  FootTrack track;
  track.side = side;
  track.lift = lift;
  track.peak = 0.45;
  track.bulge = 0;
  return track;
}

// A plant that peels off heel first and lands heel first, a little.
Plant step_plant(const Eigen::Vector2f& spot, double yaw, double down, double up) {
  return {spot, static_cast<float>(yaw), down, up,
          Curve{{down, -6}, {down + 0.08, 0}, {up - 0.12, 0}, {up, 12}}};
}

Plant flat_plant(const Eigen::Vector2f& spot, double down, double up) {
  return {spot, 0, down, up, Curve{}};
}

// The feet, then the pelvis over the point `weight` of the way from the
// `from` ankle to the other one.
void place_over_feet(BodyPose& b, const std::array<FootTrack, 2>& tracks, double t, Foot from,
                     double weight) {
  for (Foot side : {Foot::left, Foot::right}) b.feet[index(side)] = tracks[index(side)](t);
  const Eigen::Vector3f a = b.feet[index(from)].ankle, c = b.feet[index(other(from))].ankle;
  const Eigen::Vector3f over = a + static_cast<float>(weight) * (c - a);
  b.pelvis.x() = over.x();
  b.pelvis.z() = over.z();
}

int frame_after(double t) {
  return static_cast<int>(std::floor(t * kFps)) + 1;
}
int frame_at_or_after(double t) {
  return static_cast<int>(std::ceil(t * kFps - 1e-9));
}

KeyframeKind down_of(Foot side) {
  return side == Foot::left ? KeyframeKind::left_down : KeyframeKind::right_down;
}
KeyframeKind up_of(Foot side) {
  return side == Foot::left ? KeyframeKind::left_up : KeyframeKind::right_up;
}

StudioExample finish(const std::string& name, ModuleKind module,
                     const std::vector<BodyPose>& frames, std::vector<ClipKeyframe> keyframes,
                     std::vector<std::pair<Parameter, double>> intended) {
  return {name,
          module,
          studio_clip(name, frames, kFps),
          0,
          static_cast<int>(frames.size()) - 1,
          std::move(keyframes),
          std::move(intended)};
}

}  // namespace

StudioExample standing(const StandingSpec& spec) {
  // Settle: the weight goes onto the left foot, the right foot lifts and is
  // set down again; then the lean (or crouch) comes in, holds and goes.
  const double lift_off = 0.45, set_down = 0.85, end = 3.0;
  std::array<FootTrack, 2> tracks{stepping_track(Foot::left, 0), stepping_track(Foot::right, 0.09)};
  tracks[index(Foot::left)].plants = {flat_plant(own_spot(Foot::left), -1, end + 1)};
  tracks[index(Foot::right)].plants = {flat_plant(own_spot(Foot::right), -1, lift_off),
                                       flat_plant(own_spot(Foot::right), set_down, end + 1)};
  const Curve on_left{{0.2, 0.5}, {0.4, 0.2}, {0.9, 0.2}, {1.15, 0.5}};
  const Curve lean{{1.1, 0}, {1.7, 1}, {2.3, 1}, {2.9, 0}};
  std::vector<BodyPose> frames;
  for (int f = 0; f <= static_cast<int>(end * kFps); ++f) {
    const double t = f / kFps, l = lean(t);
    BodyPose b = standing_body();
    place_over_feet(b, tracks, t, Foot::left, on_left(t));
    b.tilt = static_cast<float>(spec.tilt * l);
    b.bend = static_cast<float>(spec.bend * l);
    // Balance: the hips go the other way from the lean, and back in a crouch.
    b.pelvis.x() += static_cast<float>(0.003 * spec.tilt * l);
    b.pelvis.z() -= static_cast<float>((0.002 * spec.bend + 0.25 * spec.duck) * l);
    b.pelvis.y() -= static_cast<float>(spec.duck * l);
    for (ArmPose& arm : b.arms) arm.swing = static_cast<float>(60 * spec.duck * l);
    keep_feet_in_reach(b);
    frames.push_back(b);
  }
  return finish(spec.name, ModuleKind::standing, frames,
                {{double(frame_after(lift_off)), KeyframeKind::right_up},
                 {double(frame_at_or_after(set_down)), KeyframeKind::right_down}},
                {{Parameter::tilt, spec.tilt},
                 {Parameter::bend_stretch, spec.bend},
                 {Parameter::duck, spec.duck}});
}

StudioExample standing_jump(const std::string& name, double height) {
  const double y0 = standing_body().pelvis.y();

  // Anticipation: crouch, trunk forward, arms back. Push: up onto the toes,
  // arms swing through, leaving at the speed the height needs. Flight.
  // Follow-through: land toes first, sink, and rise back to standing.
  const double crouch = 0.1 + 0.25 * height, low = 0.8, takeoff = 1.02;
  const double take_off_height = kBody.hip_height + 0.04;
  const double rise_speed = std::sqrt(2 * kGravity * (y0 + height - take_off_height));
  const double landing = takeoff + 2 * rise_speed / kGravity, settled = landing + 0.75;
  const double end = settled + 0.3;
  const auto flight = [&](double t) {
    const double u = t - takeoff;
    return take_off_height + rise_speed * u - 0.5 * kGravity * u * u;
  };
  const Curve push =
      Curve().key(0.35, y0).key(low, y0 - crouch, 0).key(takeoff, take_off_height, rise_speed);
  const Curve absorb = Curve()
                           .key(landing, take_off_height, -rise_speed)
                           .key(landing + 0.2, y0 - 0.8 * crouch, 0)
                           .key(settled, y0);
  const Curve bend{{0.35, 0}, {low, 25}, {takeoff, 5}, {landing + 0.2, 20}, {settled, 0}};
  const Curve arms{{0.35, 0},           {low, -50},  {takeoff, 70}, {(takeoff + landing) / 2, 45},
                   {landing + 0.2, 15}, {settled, 0}};
  const Curve back{{0.35, 0}, {low, -0.06}, {takeoff, 0}, {landing + 0.2, -0.05}, {settled, 0}};

  std::array<FootTrack, 2> tracks{stepping_track(Foot::left, 0.1),
                                  stepping_track(Foot::right, 0.1)};
  for (FootTrack& track : tracks) {
    const Eigen::Vector2f spot = own_spot(track.side);
    track.plants = {{spot, 0, -1, takeoff, Curve{{0.85, 0}, {takeoff, 35}}},
                    {spot, 0, landing, end + 1, Curve{{landing, 25}, {landing + 0.1, 0}}}};
    track.carry = [&](double t) {
      return t > takeoff && t < landing ? flight(t) - take_off_height : 0.0;
    };
  }

  std::vector<BodyPose> frames;
  for (int f = 0; f <= static_cast<int>(end * kFps); ++f) {
    const double t = f / kFps;
    BodyPose b = standing_body();
    place_over_feet(b, tracks, t, Foot::left, 0.5);
    b.pelvis.y() = static_cast<float>(t <= takeoff ? push(t) : t < landing ? flight(t) : absorb(t));
    b.pelvis.z() += static_cast<float>(back(t));
    b.bend = static_cast<float>(bend(t));
    for (ArmPose& arm : b.arms) {
      arm.swing = static_cast<float>(arms(t));
      arm.elbow = static_cast<float>(15 + 0.2 * std::abs(arms(t)));
    }
    keep_feet_in_reach(b);
    frames.push_back(b);
  }
  return finish(name, ModuleKind::standing_jump, frames,
                {{double(static_cast<int>(std::floor(takeoff * kFps))), KeyframeKind::takeoff},
                 {double(frame_at_or_after(landing)), KeyframeKind::landing}},
                {{Parameter::height, height}});
}

StudioExample turn(const std::string& name, double angle) {
  // Four steps, turning foot first: it opens a third of the way, the other
  // foot follows to two thirds, then both close on the new facing. The body
  // turns between its feet, the shoulders and head a little ahead.
  const Foot lead = angle > 0 ? Foot::left : Foot::right, trail = other(lead);
  std::array<double, 4> up, down;
  for (int i = 0; i < 4; ++i) {
    up[i] = 0.3 + 0.42 * i;
    down[i] = up[i] + 0.32;
  }
  const double end = down[3] + 0.55;
  std::array<FootTrack, 2> tracks{stepping_track(Foot::left, 0.08),
                                  stepping_track(Foot::right, 0.08)};
  const auto spot = [](Foot side, double yaw) { return turned(own_spot(side), yaw); };
  tracks[index(lead)].plants = {step_plant(spot(lead, 0), 0, -1, up[0]),
                                step_plant(spot(lead, angle / 3), angle / 3, down[0], up[2]),
                                step_plant(spot(lead, angle), angle, down[2], end + 1)};
  tracks[index(trail)].plants = {
      step_plant(spot(trail, 0), 0, -1, up[1]),
      step_plant(spot(trail, 2 * angle / 3), 2 * angle / 3, down[1], up[3]),
      step_plant(spot(trail, angle), angle, down[3], end + 1)};
  const Curve facing{{up[0] - 0.1, 0},
                     {down[0] - 0.1, angle / 6},
                     {down[1] - 0.1, angle / 2},
                     {down[2] - 0.1, 5 * angle / 6},
                     {down[3], angle}};
  // The weight is on the foot that stays: the trailing one while the lead steps.
  Curve on_lead;
  on_lead.key(0.15, 0.5);
  for (int i = 0; i < 4; ++i) {
    const double w = i % 2 == 0 ? 0.2 : 0.8;
    on_lead.key(up[i] - 0.08, w).key(down[i], w);
  }
  on_lead.key(down[3] + 0.3, 0.5);
  const Curve dip{{0.2, 0}, {up[0], -0.015}, {down[3], -0.015}, {end - 0.1, 0}};

  std::vector<BodyPose> frames;
  for (int f = 0; f <= static_cast<int>(end * kFps); ++f) {
    const double t = f / kFps;
    BodyPose b = standing_body();
    place_over_feet(b, tracks, t, trail, on_lead(t));
    b.pelvis.y() += static_cast<float>(dip(t));
    b.facing = static_cast<float>(facing(t));
    b.shoulder_yaw = static_cast<float>(0.12 * facing.slope(t));
    b.head_yaw = static_cast<float>(0.3 * facing.slope(t));
    for (ArmPose& arm : b.arms) arm.spread = 10;
    keep_feet_in_reach(b);
    frames.push_back(b);
  }
  std::vector<ClipKeyframe> keys;
  for (int i = 0; i < 4; ++i) {
    const Foot side = i % 2 == 0 ? lead : trail;
    keys.push_back({double(frame_after(up[i])), up_of(side)});
    keys.push_back({double(frame_at_or_after(down[i])), down_of(side)});
  }
  return finish(name, angle > 0 ? ModuleKind::turn_left : ModuleKind::turn_right, frames,
                std::move(keys), {{Parameter::angle, angle}});
}

StudioExample step(const std::string& name, ModuleKind module, double angle) {
  // Weight onto the trailing foot, the leading foot steps, the weight follows
  // it, the trailing foot joins: the figure ends as it began, 32 cm away.
  constexpr double distance = 0.32;
  const Foot lead = module == ModuleKind::step_left ? Foot::left : Foot::right, trail = other(lead);
  const Eigen::Vector2f move = turned({0.0f, static_cast<float>(distance)}, angle);
  const double lead_up = 0.45, lead_down = 0.85, trail_up = 1.05, trail_down = 1.45, end = 2.0;
  std::array<FootTrack, 2> tracks{stepping_track(Foot::left, 0.08),
                                  stepping_track(Foot::right, 0.08)};
  tracks[index(lead)].plants = {step_plant(own_spot(lead), 0, -1, lead_up),
                                step_plant(own_spot(lead) + move, 0, lead_down, end + 1)};
  tracks[index(trail)].plants = {step_plant(own_spot(trail), 0, -1, trail_up),
                                 step_plant(own_spot(trail) + move, 0, trail_down, end + 1)};
  const Curve on_lead{{0.25, 0.5},     {lead_up, 0.2},    {lead_down, 0.2},
                      {trail_up, 0.8}, {trail_down, 0.8}, {1.8, 0.5}};
  const Curve dip{{0.3, 0}, {0.6, -0.02}, {1.3, -0.02}, {1.8, 0}};

  std::vector<BodyPose> frames;
  for (int f = 0; f <= static_cast<int>(end * kFps); ++f) {
    const double t = f / kFps;
    BodyPose b = standing_body();
    place_over_feet(b, tracks, t, trail, on_lead(t));
    b.pelvis.y() += static_cast<float>(dip(t));
    for (ArmPose& arm : b.arms) arm.spread = 8;
    keep_feet_in_reach(b);
    frames.push_back(b);
  }
  const double wrapped = std::remainder(angle, 360.0);
  return finish(name, module, frames,
                {{double(frame_at_or_after(lead_down)), down_of(lead)},
                 {double(frame_at_or_after(trail_down)), down_of(trail)}},
                {{Parameter::angle, wrapped <= -180 ? wrapped + 360 : wrapped}});
}

}  // namespace penmime::studio
