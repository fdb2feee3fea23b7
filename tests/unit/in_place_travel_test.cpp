// An in-place clip's travel comes from its planted feet: the stance foot's
// backward slide becomes the root's forward motion, and between stances the
// root keeps the pace, from the clip's first frame (a cycle) to its last.

#include <gtest/gtest.h>

#include <cmath>

#include "penmime/pipeline/in_place_travel.h"
#include "penmime/pipeline/root_motion.h"

namespace penmime {
namespace {

// A root and two feet hanging from it, 24 frames at 24 fps. Each foot is on
// the ground for `stance` frames from `touchdown` (left) and 12 frames later
// (right), sliding back at `speed` m/s; in the air it swings forward.
Clip running_in_place(int touchdown, int stance, float speed) {
  Clip clip;
  clip.name = "run";
  clip.skeleton.names = {"root", "foot_l", "foot_r"};
  clip.skeleton.parents = {-1, 0, 0};
  clip.skeleton.rest_offsets = {Eigen::Vector3f::Zero(), Eigen::Vector3f(0.1f, 0, 0),
                                Eigen::Vector3f(-0.1f, 0, 0)};
  clip.frame_time = 1.0 / 24;
  clip.allocate(24, false);
  const float step = speed / 24;
  for (int f = 0; f < 24; ++f)
    for (int side = 0; side < 2; ++side) {
      const int k = ((f - touchdown - 12 * side) % 24 + 24) % 24;  // frames since touchdown
      const float z = k < stance ? -step * k : -step * (stance - 1) + step * (k - stance + 1);
      clip.translations[size_t(f) * 3 + 1 + side] =
          Eigen::Vector3f(side ? -0.1f : 0.1f, k < stance ? 0.0f : 0.3f, z);
    }
  return clip;
}

TEST(InPlaceTravel, TheRootKeepsThePaceOfTheStancesFromTheFirstFrame) {
  const std::array<Leg, 2> legs{Leg{-1, -1, 1, -1}, Leg{-1, -1, 2, -1}};
  for (int touchdown : {0, 3, 7, 11})
    for (int stance : {2, 3, 6})
      for (float speed : {2.0f, 6.0f}) {
        Clip clip = running_in_place(touchdown, stance, speed);
        std::vector<FootContact> contacts;
        for (int side = 0; side < 2; ++side) {
          const int first = (touchdown + 12 * side) % 24;
          const int last = std::min(first + stance - 1, 23);
          contacts.push_back({static_cast<Foot>(side), first, last});
        }
        const double added = add_travel_from_feet(clip, contacts, legs);
        const std::vector<Eigen::Vector3f> world = world_positions(clip);
        // Planted feet stay put.
        for (const FootContact& c : contacts)
          for (int f = c.first_frame; f < c.last_frame; ++f) {
            const int j = 1 + static_cast<int>(c.foot);
            EXPECT_NEAR(world[size_t(f + 1) * 3 + j].z(), world[size_t(f) * 3 + j].z(), 1e-5f)
                << "touchdown " << touchdown << " stance " << stance << " frame " << f;
          }
        // The root moves at the stance's pace over every frame step, the
        // first ones before any touchdown included.
        for (int f = 0; f + 1 < 24; ++f)
          EXPECT_NEAR(world[size_t(f + 1) * 3].z() - world[size_t(f) * 3].z(), speed / 24, 1e-5f)
              << "touchdown " << touchdown << " stance " << stance << " frame " << f;
        EXPECT_NEAR(added, speed, 1e-3 * speed) << "touchdown " << touchdown;
      }
}

}  // namespace
}  // namespace penmime
