// Walk and run cycles, and the walking jump, built from a gait's key poses.

#include <algorithm>
#include <cmath>

#include "penmime/pipeline/studio_animation.h"
#include "penmime/pipeline/studio_builders.h"

namespace penmime::studio {
namespace {

// How one gait moves at one speed: timing, foot placement and the key poses
// of the right foot's step (the left's mirrors it half a cycle later).
struct GaitStyle {
  double cadence;   // steps per second
  double duty;      // fraction of the cycle each foot is on the ground
  double width;     // metres between the left and right ankle lines
  double plant_at;  // fraction of the stance at which the hip passes over the ankle
  // Foot pitch through the stance: heel strike (toes up), heel rise (fraction
  // of the stance), toe-off (heel up), degrees.
  double strike, heel_off, toe_off;
  double lift, peak;  // swing: how high, and when (fraction of the swing)
  StepKeys height;    // pelvis, metres from its standing height
  StepKeys sway;      // pelvis, metres toward the figure's left
  StepKeys hip_yaw;   // degrees, > 0 brings the right hip forward
  StepKeys hip_roll;  // degrees, > 0 raises the left hip
  StepKeys arm;       // left arm's swing, degrees forward; the right arm's is its opposite
  double lean;        // degrees the trunk leans forward into the gait
  double elbow;       // degrees of elbow flexion, more as the arm swings forward
  double counter;     // shoulders turn against the hips by this fraction of the hips' turn
};

// Walking: contact, down (the lowest, taking the weight), passing (the body
// rides over the straight standing leg), up (the push from the back foot).
GaitStyle walk_style(double v) {
  const double a = std::clamp(v / 1.3, 0.5, 1.4);  // the faster, the bigger the motion
  const std::array<double, 4> poses{0.0, 0.09, 0.22, 0.36};
  return {.cadence = 1.25 + 0.6 * v,
          .duty = 0.63 - 0.03 * v,
          .width = 0.16,
          .plant_at = 0.42,
          .strike = -(8 + 8 * v),
          .heel_off = 0.55,
          .toe_off = 35 + 10 * v,
          .lift = 0.06 + 0.02 * v,
          .peak = 0.4,
          .height = {poses, {-0.015 * a, -0.03 * a, 0.0, 0.005 * a}, false},
          .sway = {poses, {0.004, -0.012, -0.02, -0.014}},
          .hip_yaw = {poses, {4 * a, 3 * a, 0, -3 * a}},
          .hip_roll = {poses, {0, -4, -3, -1}},
          .arm = {poses, {(7 + 12 * v) * 0.9, 7 + 12 * v, (7 + 12 * v) * 0.2, -(7 + 12 * v) * 0.6}},
          .lean = 2 + 2 * v,
          .elbow = 12 + 8 * v,
          .counter = 0.7};
}

// Running: contact, down (mid-stance, the leg compressed), passing (toe-off),
// up (the top of the flight).
GaitStyle run_style(double v) {
  const std::array<double, 4> poses{0.0, 0.12, 0.28, 0.4};
  return {.cadence = 2.55 + 0.12 * v,
          .duty = 0.42 - 0.03 * v,
          .width = 0.12,
          .plant_at = 0.42,
          .strike = -4,
          .heel_off = 0.4,
          .toe_off = 45 + 3 * v,
          .lift = 0.16 + 0.04 * v,
          .peak = 0.35,
          .height = {poses, {-0.05, -0.075, -0.035, -0.02}, false},
          .sway = {poses, {0.0, -0.008, -0.01, -0.005}},
          .hip_yaw = {poses, {6 + 1.5 * v, 4 + v, -1, -(5 + v)}},
          .hip_roll = {poses, {0, -5, -2.5, 0}},
          .arm = {poses, {(18 + 4 * v) * 0.9, 18 + 4 * v, (18 + 4 * v) * 0.1, -(18 + 4 * v) * 0.7}},
          .lean = 5 + 1.5 * v,
          .elbow = 70 + 4 * v,
          .counter = 0.8};
}

// Steps alternate, the right foot on even steps (step 0 lands at time 0).
Foot foot_of_step(int k) {
  return (k % 2 + 2) % 2 == 0 ? Foot::right : Foot::left;
}

float side_x(const GaitStyle& s, Foot side) {
  return static_cast<float>((side == Foot::left ? 0.5 : -0.5) * s.width);
}

Curve stance_pitch(const GaitStyle& s, double down, double up) {
  const double stance = up - down;
  return {{down, s.strike},
          {down + 0.12 * stance, 0},
          {down + s.heel_off * stance, 0},
          {up, s.toe_off}};
}

// The plant of step k: down at k half-cycles, where the hip will pass over it.
Plant gait_plant(const GaitStyle& s, const Path& path, double cycle, int k) {
  const double down = k * cycle / 2, up = down + s.duty * cycle;
  const double over = down + s.plant_at * (up - down);
  return {path.at(over, {side_x(s, foot_of_step(k)), 0}),
          path.facing(over),
          down,
          up,
          stance_pitch(s, down, up),
          over};
}

FootTrack empty_track(const GaitStyle& s, const Path& path, Foot side) {
  FootTrack track;
  track.side = side;
  track.path = &path;
  track.lift = s.lift;
  track.peak = s.peak;
  return track;
}

std::array<FootTrack, 2> gait_tracks(const GaitStyle& s, const Path& path, double cycle,
                                     int first_step, int last_step) {
  std::array<FootTrack, 2> tracks{empty_track(s, path, Foot::left),
                                  empty_track(s, path, Foot::right)};
  for (int k = first_step; k <= last_step; ++k)
    tracks[static_cast<int>(foot_of_step(k))].plants.push_back(gait_plant(s, path, cycle, k));
  return tracks;
}

ArmPose swinging_arm(const GaitStyle& s, double swing) {
  return {static_cast<float>(swing), static_cast<float>(s.elbow + 0.3 * std::max(swing, 0.0)), 6};
}

// The body at time t, `phase` through the cycle (0 at the right foot's contact).
BodyPose gait_body(const GaitStyle& s, const Path& path, double t, double phase,
                   const std::array<FootTrack, 2>& tracks) {
  BodyPose b;
  const Eigen::Vector2f ground = path.at(t, {static_cast<float>(s.sway(phase)), 0});
  b.pelvis = {ground.x(), static_cast<float>(kBody.hip_height + s.height(phase)), ground.y()};
  b.facing = path.facing(t);
  b.hip_yaw = static_cast<float>(s.hip_yaw(phase));
  b.hip_roll = static_cast<float>(s.hip_roll(phase));
  b.shoulder_yaw = static_cast<float>(-s.counter * b.hip_yaw);
  b.bend = static_cast<float>(s.lean);
  b.head_yaw = static_cast<float>(0.25 * path.turn_rate);  // looks a quarter second ahead
  const double swing = s.arm(phase);
  b.arms = {swinging_arm(s, swing), swinging_arm(s, -swing)};
  for (Foot side : {Foot::left, Foot::right})
    b.feet[static_cast<int>(side)] = tracks[static_cast<int>(side)](t);
  return b;
}

int frames_per_step(const GaitStyle& s) {
  return static_cast<int>(std::lround(kFps / s.cadence));
}

}  // namespace

StudioExample locomotion(const LocomotionSpec& spec) {
  const GaitStyle s = spec.run ? run_style(spec.speed) : walk_style(spec.speed);
  // A whole number of frames per step, so the cycle closes on a frame.
  const int step = frames_per_step(s), cycle_frames = 2 * step;
  const double cycle = cycle_frames / kFps;
  const Path path{spec.speed, spec.turn_rate};
  const std::array<FootTrack, 2> tracks = gait_tracks(s, path, cycle, -3, 5);
  const auto body_at = [&](double t) {
    BodyPose b = gait_body(s, path, t, t / cycle, tracks);
    b.bend += static_cast<float>(spec.bend);
    b.tilt = static_cast<float>(spec.tilt);
    b.pelvis.y() -= static_cast<float>(spec.duck);
    keep_feet_in_reach(b);
    return b;
  };
  // The clip runs `lead` frames either side of the cycle and opens on the
  // pose of the left foot's stance where arms and legs balance front to back
  // and the hips face ahead: the importer and the analysis take the figure's
  // facing from its first frame's left/right joints, fixed to the pelvis.
  const auto misread = [&](int f) {
    const BodyPose b = body_at(-f / kFps);
    return std::abs(facing_from_sides(b) - b.hip_yaw);
  };
  int lead = step / 2;
  for (int f = 3; f < step; ++f)
    if (misread(f) < misread(lead)) lead = f;
  std::vector<BodyPose> frames;
  for (int f = 0; f <= cycle_frames + 2 * lead; ++f) frames.push_back(body_at((f - lead) / kFps));
  return {spec.name,
          ModuleKind::locomotion,
          studio_clip(spec.name, frames, kFps),
          lead,
          lead + cycle_frames,
          {{double(lead), KeyframeKind::right_down},
           {double(lead + step), KeyframeKind::left_down},
           {double(lead + cycle_frames), KeyframeKind::right_down}},
          {{Parameter::speed, spec.speed},
           {Parameter::angle, spec.turn_rate},
           {Parameter::tilt, spec.tilt},
           {Parameter::bend_stretch, s.lean + spec.bend},
           {Parameter::duck, spec.duck}}};
}

StudioExample walking_jump(const std::string& name, double speed, double height) {
  const GaitStyle s = walk_style(speed);
  const int step = frames_per_step(s), lead = step / 2;
  const double cycle = 2 * step / kFps, half = cycle / 2;
  const Path path{speed, 0};

  // Timing: two walking steps, the right foot's gather step landing a cycle
  // in and pushing off 0.3 s later; the flight lasts what the height takes.
  const double gather = cycle, takeoff = gather + 0.3;
  std::array<FootTrack, 2> tracks = gait_tracks(s, path, cycle, -3, 1);

  // Heights: the jump rises `height` above the first frame's pelvis, from a
  // take-off with the body stretched on the toes.
  BodyPose first = gait_body(s, path, -lead / kFps, -lead / kFps / cycle, tracks);
  keep_feet_in_reach(first);
  const double take_off_height = kBody.hip_height - 0.01;
  const double apex = first.pelvis.y() + height;
  const double rise_speed = std::sqrt(2 * kGravity * (apex - take_off_height));
  const double landing = takeoff + 2 * rise_speed / kGravity;
  const auto flight = [&](double t) {
    const double u = t - takeoff;
    return take_off_height + rise_speed * u - 0.5 * kGravity * u * u;
  };
  // Before the jump the walk's phase is t / cycle; after it, the landing is
  // the left foot's contact, half a cycle.
  const auto phase = [&](double t) {
    return t < landing ? t / cycle : 0.5 + (t - landing) / cycle;
  };

  // The feet: the gather plant rolls onto the toes for the push; the left
  // foot lands toes first; then the walk resumes.
  const float right = side_x(s, Foot::right), left = side_x(s, Foot::left);
  tracks[1].plants.push_back(
      {path.at(gather + 0.15, {right, 0}), 0, gather, takeoff,
       Curve{{gather, s.strike}, {gather + 0.06, 0}, {gather + 0.16, 0}, {takeoff, 40}},
       gather + 0.15});
  const double stance = s.duty * cycle;
  tracks[0].plants.push_back({path.at(landing + 0.3 * stance, {left, 0}), 0, landing,
                              landing + stance,
                              Curve{{landing, 12},
                                    {landing + 0.08, 0},
                                    {landing + s.heel_off * stance, 0},
                                    {landing + stance, s.toe_off}},
                              landing + 0.3 * stance});
  for (int k = 1; k <= 4; ++k) {
    const double down = landing + k * half, up = down + stance;
    const Foot side = k % 2 == 1 ? Foot::right : Foot::left;
    tracks[static_cast<int>(side)].plants.push_back(
        {path.at(down + s.plant_at * stance, {side_x(s, side), 0}), 0, down, up,
         stance_pitch(s, down, up), down + s.plant_at * stance});
  }
  for (FootTrack& track : tracks)
    track.carry = [&](double t) {
      return t > takeoff && t < landing ? flight(t) - take_off_height : 0.0;
    };

  // The pelvis: the walk's bob, then anticipation (down onto the gather leg),
  // the push (up to the take-off speed), the ballistic flight, the landing
  // absorbed (follow-through) and back into the walk.
  const auto walk_height = [&](double t) { return kBody.hip_height + s.height(phase(t)); };
  const auto walk_slope = [&](double t) {
    return (walk_height(t + 1e-3) - walk_height(t - 1e-3)) / 2e-3;
  };
  const double settled = landing + 0.45;
  const Curve push = Curve()
                         .key(gather, walk_height(gather), walk_slope(gather))
                         .key(gather + 0.15, walk_height(gather) - 0.06 - 0.1 * height, 0)
                         .key(takeoff, take_off_height, rise_speed);
  const Curve absorb = Curve()
                           .key(landing, take_off_height, -rise_speed)
                           .key(landing + 0.15, take_off_height - 0.08 - 0.1 * height, 0)
                           .key(settled, walk_height(settled), walk_slope(settled));
  const Curve arms{{gather, 0},          {gather + 0.15, -35},
                   {takeoff, 55},        {(takeoff + landing) / 2, 40},
                   {landing + 0.15, 15}, {settled, 0}};
  const Curve bend{
      {gather, 0}, {gather + 0.15, 12}, {takeoff, 2}, {landing + 0.15, 12}, {settled, 0}};
  const auto jumping = [&](double t) {  // how much the jump, not the walk, drives the body
    return t < landing ? smoothstep((t - gather) / 0.15)
                       : 1 - smoothstep((t - landing - 0.1) / 0.35);
  };

  const double end = landing + 1.25 * cycle;  // same phase as the first frame
  std::vector<BodyPose> frames;
  for (int f = 0; (f - lead) / kFps <= end; ++f) {
    const double t = (f - lead) / kFps, w = jumping(t);
    BodyPose b = gait_body(s, path, t, phase(t), tracks);
    const Eigen::Vector2f ground = path.at(t, {static_cast<float>((1 - w) * s.sway(phase(t))), 0});
    b.pelvis.x() = ground.x();
    b.pelvis.z() = ground.y();
    if (t >= gather && t <= takeoff) b.pelvis.y() = static_cast<float>(push(t));
    if (t > takeoff && t < landing) b.pelvis.y() = static_cast<float>(flight(t));
    if (t >= landing && t <= settled) b.pelvis.y() = static_cast<float>(absorb(t));
    b.hip_yaw *= static_cast<float>(1 - w);
    b.hip_roll *= static_cast<float>(1 - w);
    b.shoulder_yaw *= static_cast<float>(1 - w);
    b.bend += static_cast<float>(w * bend(t));
    for (ArmPose& arm : b.arms) {
      arm.swing = static_cast<float>((1 - w) * arm.swing + w * arms(t));
      arm.elbow = static_cast<float>((1 - w) * arm.elbow + w * 30);
    }
    keep_feet_in_reach(b);
    frames.push_back(b);
  }
  const int takeoff_frame = lead + static_cast<int>(std::floor(takeoff * kFps));
  const int landing_frame = lead + static_cast<int>(std::ceil(landing * kFps));
  const int last = static_cast<int>(frames.size()) - 1;
  return {name,
          ModuleKind::jump,
          studio_clip(name, frames, kFps),
          0,
          last,
          {{double(takeoff_frame), KeyframeKind::takeoff},
           {double(landing_frame), KeyframeKind::landing}},
          {{Parameter::speed, speed}, {Parameter::height, height}}};
}

}  // namespace penmime::studio
