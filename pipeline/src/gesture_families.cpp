// The gesture families' pen traces (gesture_families.h). Directions are
// headings in degrees: 0 away from the user (the standing figure's forward,
// world +Z), positive to the left (DESIGN §2: tablet -x is world +X).

#include "penmime/pipeline/gesture_families.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace penmime::gestures {
namespace {

constexpr std::array kFamilies = {
    Family::start_walk,
    Family::stop,
    Family::run,
    Family::curve_left,
    Family::curve_right,
    Family::turn_around,
    Family::turn_in_place_left,
    Family::turn_in_place_right,
    Family::forward_stroke,
    Family::step_left,
    Family::step_right,
    Family::step_back,
    Family::standing_jump,
    Family::walking_jump,
    Family::slow_press,
    Family::held_duck,
    Family::held_tilt_left,
    Family::held_tilt_right,
    Family::held_bend,
    Family::held_stretch,
    Family::lean_walk,
    Family::leave_range,
};
constexpr std::array<std::string_view, kFamilies.size() + 1> kNames = {
    "start_walk",
    "stop",
    "run",
    "curve_left",
    "curve_right",
    "turn_around",
    "turn_in_place_left",
    "turn_in_place_right",
    "forward_stroke",
    "step_left",
    "step_right",
    "step_back",
    "standing_jump",
    "walking_jump",
    "slow_press",
    "held_duck",
    "held_tilt_left",
    "held_tilt_right",
    "held_bend",
    "held_stretch",
    "lean_walk",
    "leave_range",
    "unintended_walk",
};

constexpr std::array<double, 4> kRates = {100, 133, 200, 240};  // Hz
constexpr double kDropped = 0.02;                               // share of samples lost
constexpr double kTremor = 0.3;                                 // mm
constexpr double kSpeedVariation = 0.4, kDirectionNoise = 10;   // ±, ± degrees

// SplitMix64: the same numbers everywhere (std distributions differ by library).
class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed) {}
  uint64_t next() {
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform(double a, double b) { return a + (b - a) * double(next() >> 11) * 0x1p-53; }
  bool chance(double p) { return uniform(0, 1) < p; }
  double speed(double nominal) {
    return nominal * uniform(1 - kSpeedVariation, 1 + kSpeedVariation);
  }
  double heading(double nominal) { return nominal + uniform(-kDirectionNoise, kDirectionNoise); }

 private:
  uint64_t state_;
};

// Minimum-jerk position profile over u in [0, 1] (Flash & Hogan): its
// velocity peaks at 1.875 times the mean.
double min_jerk(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10 - 15 * u + 6 * u * u);
}

Eigen::Vector2d tablet_direction(double heading_degrees) {
  const double h = heading_degrees * M_PI / 180;
  return {-std::sin(h), -std::cos(h)};
}

// Writes samples at the hand's rate: a smooth tremor on the position, a few
// samples lost on the way.
class Pen {
 public:
  explicit Pen(Random& random) : random_(random), rate_(kRates[random.next() % kRates.size()]) {
    for (auto& f : tremor_) f = {random.uniform(8, 12), random.uniform(0, 2 * M_PI)};
  }
  double rate() const { return rate_; }
  double now() const { return double(n_) / rate_; }

  void hold(double seconds) {
    for (int k = 0, steps = int(std::lround(seconds * rate_)); k < steps; ++k) sample();
  }
  // A stroke at `speed` mm/s: eased in over `ramp_in`, out over `ramp_out`
  // (minimum-jerk speed ramps), its heading turning at `turn_rate` deg/s.
  void stroke(double heading, double speed, double seconds, double ramp_in, double ramp_out,
              double turn_rate = 0) {
    const int steps = int(std::lround(seconds * rate_));
    for (int k = 0; k < steps; ++k) {
      const double t = (k + 0.5) / rate_;
      double v = speed;
      if (ramp_in > 0 && t < ramp_in) v *= min_jerk(t / ramp_in);
      if (ramp_out > 0 && t > seconds - ramp_out) v *= min_jerk((seconds - t) / ramp_out);
      position_ += v / rate_ * tablet_direction(heading + turn_rate * t);
      sample();
    }
  }
  // A minimum-jerk move of `distance` mm: a flick.
  void flick(double heading, double distance, double seconds) {
    const int steps = std::max(1, int(std::lround(seconds * rate_)));
    const Eigen::Vector2d start = position_, d = distance * tablet_direction(heading);
    for (int k = 1; k <= steps; ++k) {
      position_ = start + min_jerk(double(k) / steps) * d;
      sample();
    }
  }
  // From moving at `speed` along `heading` to moving the opposite way, the
  // velocity passing through zero halfway (minimum-jerk), over `seconds`.
  void reverse(double heading, double speed, double seconds) {
    const int steps = std::max(1, int(std::lround(seconds * rate_)));
    const Eigen::Vector2d d = tablet_direction(heading);
    for (int k = 0; k < steps; ++k) {
      const double u = (k + 0.5) / steps;
      position_ += speed * (1 - 2 * min_jerk(u)) / rate_ * d;
      sample();
    }
  }
  // Pressure to `to` over `seconds`, eased (minimum-jerk) or linear.
  void press_to(float to, double seconds, bool eased) {
    const float from = pressure_;
    const int steps = std::max(1, int(std::lround(seconds * rate_)));
    for (int k = 1; k <= steps; ++k) {
      const double u = double(k) / steps;
      pressure_ = from + float((eased ? min_jerk(u) : u)) * (to - from);
      sample();
    }
  }
  void tilt_to(float tilt_x, float tilt_y, double seconds) {
    const float x0 = tilt_x_, y0 = tilt_y_;
    const int steps = std::max(1, int(std::lround(seconds * rate_)));
    for (int k = 1; k <= steps; ++k) {
      const float u = float(min_jerk(double(k) / steps));
      tilt_x_ = x0 + u * (tilt_x - x0);
      tilt_y_ = y0 + u * (tilt_y - y0);
      sample();
    }
  }
  // Unawares: the pen's tilt swings by up to `tilt` degrees along a
  // direction at `tilt_hz`; its pressure swings between `low` and `high` at
  // `pressure_hz` (touching the tablet now and then when `low` is 0).
  struct Wobble {
    double tilt = 0, tilt_hz = 1, tilt_direction = 0, tilt_phase = 0;
    double low = 0, high = 0, pressure_hz = 1, pressure_phase = 0;
  };
  void wobble(const Wobble& w) { wobble_ = w; }
  void set_in_range(bool in_range) { in_range_ = in_range; }
  // A motion under whatever else the pen does (a press while walking).
  void drift(double heading, double speed) { drift_ = speed * tablet_direction(heading); }
  // The samples stop (the pen was lifted away, or the device went quiet).
  void silence(double seconds) { n_ += std::lround(seconds * rate_); }
  std::vector<PenSample> take() { return std::move(samples_); }

 private:
  void sample() {
    const double t = now();
    ++n_;
    position_ += drift_ / rate_;
    if (!samples_.empty() && random_.chance(kDropped)) return;
    Eigen::Vector2d tremor = Eigen::Vector2d::Zero();
    for (int axis = 0; axis < 2; ++axis) {
      const auto& [frequency, phase] = tremor_[axis];
      tremor[axis] = kTremor * std::sin(2 * M_PI * frequency * t + phase);
    }
    const Wobble& w = wobble_;
    const double swing = w.tilt * std::sin(2 * M_PI * w.tilt_hz * t + w.tilt_phase);
    const double press = 0.5 + 0.5 * std::sin(2 * M_PI * w.pressure_hz * t + w.pressure_phase);
    const double touch =
        w.low > 0 ? w.low + (w.high - w.low) * press : std::max(0.0, w.high * (2 * press - 1));
    PenSample s;
    s.t = t;
    s.x = float(position_.x() + tremor.x());
    s.y = float(position_.y() + tremor.y());
    s.pressure = std::clamp(pressure_ + float(touch), 0.0f, 1.0f);
    s.tilt_x = tilt_x_ + float(swing * std::cos(w.tilt_direction));
    s.tilt_y = tilt_y_ + float(swing * std::sin(w.tilt_direction));
    s.buttons = s.pressure > 0 ? 1 : 0;
    s.in_range = in_range_;
    samples_.push_back(s);
  }

  Random& random_;
  double rate_;
  std::array<std::pair<double, double>, 2> tremor_{};  // per axis: Hz, phase
  int64_t n_ = 0;                                      // samples written or lost
  Eigen::Vector2d position_{150, 150}, drift_ = Eigen::Vector2d::Zero();
  float pressure_ = 0, tilt_x_ = 0, tilt_y_ = 0;
  Wobble wobble_;
  bool in_range_ = true;
  std::vector<PenSample> samples_;
};

Eigen::Vector2f world_direction(double heading_degrees) {
  const double h = heading_degrees * M_PI / 180;
  return {float(std::sin(h)), float(std::cos(h))};
}

// A quick press-release, as in the sweep: each part under 0.1 s or so.
void tap(Pen& pen, Random& r, GestureInstance& g) {
  const bool eased = r.chance(0.5);
  g.peak_pressure = float(r.uniform(0.4, 1.0));
  pen.press_to(g.peak_pressure, r.uniform(0.02, 0.08), eased);
  pen.hold(r.uniform(0, 0.2));
  pen.press_to(0, r.uniform(0.01, 0.05), eased);
  g.event = pen.now();
}

// A walk straight ahead (within the direction noise), eased in.
double walk(Pen& pen, Random& r, GestureInstance& g, double nominal_speed, double seconds,
            double ramp_out) {
  const double heading = r.heading(0), speed = r.speed(nominal_speed);
  g.event = pen.now();
  g.direction = world_direction(heading);
  g.pen_speed = float(speed);
  pen.stroke(heading, speed, seconds, r.uniform(0.15, 0.4), ramp_out);
  g.event_end = pen.now();
  return heading;
}

void held_tilt(Pen& pen, Random& r, GestureInstance& g, float tilt_x, float tilt_y) {
  pen.tilt_to(tilt_x, tilt_y, r.uniform(0.2, 0.5));
  g.event = pen.now();
  pen.hold(r.uniform(3, 4));
  g.event_end = pen.now();
  pen.tilt_to(0, 0, 0.4);
}

void generate(Family family, Pen& pen, Random& r, GestureInstance& g) {
  pen.hold(r.uniform(0.5, 1.0));
  switch (family) {
    case Family::start_walk:
      walk(pen, r, g, 70, 2.5, 0.25);
      break;
    case Family::stop:
      walk(pen, r, g, 70, 2.5, r.uniform(0.1, 0.3));
      g.event = g.event_end;  // timed from the pen coming to rest
      pen.hold(2.5);
      g.event_end = pen.now();
      break;
    case Family::run:
      walk(pen, r, g, 200, 2.5, 0.25);
      break;
    case Family::curve_left:
    case Family::curve_right: {
      const double heading = r.heading(0), speed = r.speed(65);
      const double rate = (family == Family::curve_left ? 1 : -1) * r.uniform(20, 40);
      pen.stroke(heading, speed, 1.0, r.uniform(0.15, 0.4), 0);
      g.event = pen.now();
      pen.stroke(heading, speed, 3.0, 0, 0.25, rate);
      g.event_end = pen.now();
      g.direction = world_direction(heading + 3.0 * rate);  // the pen's heading at the end
      g.pen_speed = float(speed);
      break;
    }
    case Family::turn_around: {
      // The range of speeds (30-175 mm/s), reversed within a fifth of a second or so.
      const double heading = r.heading(0), speed = r.uniform(30, 175), flip = r.uniform(0.1, 0.3);
      pen.stroke(heading, speed, 2.5, r.uniform(0.15, 0.4), 0);
      const double back = heading + 180 + r.uniform(-kDirectionNoise, kDirectionNoise);
      pen.reverse(back - 180, speed, flip);
      g.event = pen.now() - flip / 2;  // the velocity's reversal
      pen.stroke(back, speed, 3.0, 0, 0.25);
      g.event_end = pen.now();
      g.direction = world_direction(back);
      g.pen_speed = float(speed);
      break;
    }
    case Family::turn_in_place_left:
    case Family::turn_in_place_right: {
      // A natural small forward flick (up to 15 mm, at any speed), a pause, then sideways.
      const double distance = r.uniform(4, 15), speed = r.uniform(15, 80);
      pen.flick(r.heading(0), distance, 1.875 * distance / speed);
      pen.hold(r.uniform(0, 0.25));
      const double side = r.heading(family == Family::turn_in_place_left ? 90 : -90);
      g.event = pen.now();
      g.direction = world_direction(side);
      g.pen_speed = float(r.speed(60));
      pen.stroke(side, g.pen_speed, r.uniform(0.6, 1.0), r.uniform(0.1, 0.25), 0.15);
      g.event_end = pen.now();
      break;
    }
    case Family::forward_stroke: {
      // Eased in slowly: the slow start must not arm a turn in place.
      const double heading = r.heading(0), speed = r.speed(70);
      g.event = pen.now();
      g.direction = world_direction(heading);
      g.pen_speed = float(speed);
      pen.stroke(heading, speed, r.uniform(2, 3), r.uniform(0.3, 0.8), 0.25);
      g.event_end = pen.now();
      break;
    }
    case Family::step_left:
    case Family::step_right:
    case Family::step_back: {
      const double nominal = family == Family::step_left    ? 90
                             : family == Family::step_right ? -90
                                                            : 180;
      const double heading = r.heading(nominal), distance = r.uniform(25, 50);
      g.event = pen.now();
      g.direction = world_direction(heading);
      pen.flick(heading, distance, r.uniform(0.4, 0.9));
      g.event_end = pen.now();
      break;
    }
    case Family::standing_jump:
      tap(pen, r, g);
      g.event_end = g.event;
      break;
    case Family::walking_jump: {
      const double heading = r.heading(0), speed = r.speed(65);
      g.direction = world_direction(heading);
      g.pen_speed = float(speed);
      const double before = r.uniform(1.5, 2.0);
      pen.stroke(heading, speed, before, r.uniform(0.15, 0.4), 0);
      // The press while the pen goes on moving: samples carry both.
      pen.drift(heading, speed);
      tap(pen, r, g);
      pen.drift(heading, 0);
      pen.stroke(heading, speed, 2.5, 0, 0.25);
      g.event_end = pen.now();
      break;
    }
    case Family::slow_press: {
      const bool eased = r.chance(0.5);
      g.peak_pressure = float(r.uniform(0.5, 1.0));
      g.event = pen.now();
      pen.press_to(g.peak_pressure, r.uniform(0.35, 1.0), eased);
      pen.hold(r.uniform(0.3, 1.5));
      g.event_end = pen.now();
      pen.press_to(0, r.uniform(0.15, 0.6), eased);
      break;
    }
    case Family::held_duck:
      g.peak_pressure = float(r.uniform(0.4, 0.9));
      pen.press_to(g.peak_pressure, r.uniform(0.3, 0.8), r.chance(0.5));
      g.event = pen.now();
      pen.hold(r.uniform(3, 4));
      g.event_end = pen.now();
      pen.press_to(0, 0.5, true);
      break;
    case Family::held_tilt_left:
      held_tilt(pen, r, g, -float(r.uniform(15, 30)), 0);
      break;
    case Family::held_tilt_right:
      held_tilt(pen, r, g, float(r.uniform(15, 30)), 0);
      break;
    case Family::held_bend:
      held_tilt(pen, r, g, 0, -float(r.uniform(15, 35)));
      break;
    case Family::held_stretch:
      held_tilt(pen, r, g, 0, float(r.uniform(10, 25)));
      break;
    case Family::lean_walk: {
      const float tilt = float((r.chance(0.5) ? 1 : -1) * r.uniform(15, 25));
      pen.tilt_to(tilt, 0, 0.3);
      walk(pen, r, g, 60, 3.0, 0.25);
      g.tilt = tilt;
      break;
    }
    case Family::unintended_walk: {
      // The hands: tilt within 10 degrees at 1-3 Hz, pressure
      // 0.05-0.2, resting on the tablet or touching it now and then.
      Pen::Wobble w;
      w.tilt = r.uniform(5, 10);
      w.tilt_hz = r.uniform(1, 3);
      w.tilt_direction = r.uniform(0, 2 * M_PI);
      w.tilt_phase = r.uniform(0, 2 * M_PI);
      w.high = r.uniform(0.1, 0.2);
      w.low = r.chance(0.5) ? r.uniform(0.05, w.high) : 0;
      w.pressure_hz = r.uniform(1, 3);
      w.pressure_phase = r.uniform(0, 2 * M_PI);
      pen.wobble(w);
      walk(pen, r, g, 60, 3.0, 0.25);
      pen.hold(0.5);
      pen.wobble({});
      break;
    }
    case Family::leave_range:
      walk(pen, r, g, 65, 2.0, 0);
      g.event = pen.now();
      if (r.chance(0.5)) {
        pen.set_in_range(false);  // out of range, still reporting as it goes
        pen.stroke(0, g.pen_speed, 1.0, 0, 0);
      } else {
        pen.silence(1.0);  // no samples at all
      }
      g.event_end = pen.now();
      return;
  }
  pen.hold(1.0);
}

}  // namespace

std::span<const Family> all_families() {
  return kFamilies;
}

std::vector<PenSample> intended_only(const GestureInstance& gesture) {
  std::vector<PenSample> out = gesture.samples;
  for (PenSample& p : out) {
    p.tilt_x = p.tilt_y = 0;
    if (gesture.family != Family::unintended_walk) continue;
    p.pressure = 0;
    p.buttons = 0;
  }
  return out;
}

std::string_view family_name(Family f) {
  return kNames[static_cast<size_t>(f)];
}

std::optional<Family> parse_family(std::string_view name) {
  for (size_t k = 0; k < kNames.size(); ++k)
    if (kNames[k] == name) return Family(k);
  return std::nullopt;
}

GestureInstance make_gesture(Family family, uint64_t seed, int index) {
  // One stream per (seed, family, index): an instance does not change when
  // the count or the families run change.
  Random r(seed * 0x100000001b3ull ^ (uint64_t(family) << 40) ^ uint64_t(index));
  r.next();
  Pen pen(r);
  GestureInstance g;
  g.family = family;
  g.seed = seed;
  g.index = index;
  g.rate_hz = pen.rate();
  generate(family, pen, r, g);
  g.samples = pen.take();
  return g;
}

}  // namespace penmime::gestures
