#pragma once
// Foot contacts of a clip (DESIGN §4): when each foot is planted, from the
// height and speed of its toe and heel (ankle), with hysteresis.

#include <array>
#include <vector>

#include "penmime/clip.h"
#include "penmime/pipeline/clip_annotations.h"

namespace penmime {

// Thresholds, relative to the figure's leg length L (hip to ankle) so that
// one setting fits a child, an adult and a 4 m robot. A toe or heel comes
// down when it is within `on_height` of its planted height and slower than
// `on_speed`; it stays down until it rises above `off_height` or moves
// faster than `off_speed`.
struct ContactThresholds {
  double on_height = 0.04, off_height = 0.07;  // x L
  double on_speed = 0.9, off_speed = 1.5;      // x L per second
  double min_duration = 0.06;                  // seconds; shorter contacts and gaps are dropped
};

// Contacts of both feet, sorted by first_frame. `clip` must be in the
// DESIGN §2 world frame (metres, +Y up). The planted height of a toe or heel
// is the 5th percentile of its height over the clip, pooled over both feet,
// so a foot held up the whole time is still measured against the ground.
std::vector<FootContact> detect_foot_contacts(const Clip& clip, const std::array<Leg, 2>& legs,
                                              const ContactThresholds& thresholds = {});

// Fraction of frames in which `foot` is in contact.
double contact_fraction(const std::vector<FootContact>& contacts, Foot foot, int frame_count);

}  // namespace penmime
