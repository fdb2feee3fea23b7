// Units and axes detection (the one-sentence rule in world_frame.h and README)
// on a small figure written in different units and axes.

#include <gtest/gtest.h>

#include <cstdio>

#include "penmime/pipeline/bvh.h"
#include "penmime/pipeline/import_error.h"
#include "penmime/pipeline/root_motion.h"
#include "penmime/pipeline/world_frame.h"

namespace penmime {
namespace {

using Eigen::Vector3f;

// A stick figure `height` units tall, feet at 0, facing +Z with its left at
// +X, written with every offset mapped through `to_file` (canonical -> file axes).
std::string figure_bvh(float height, const Eigen::Matrix3f& to_file) {
  auto offset = [&](float x, float y, float z) {
    const Vector3f v = to_file * (Vector3f(x, y, z) * height);
    char buf[96];
    std::snprintf(buf, sizeof buf, "OFFSET %.6f %.6f %.6f", v.x(), v.y(), v.z());
    return std::string(buf);
  };
  return "HIERARCHY\nROOT Hips\n{\n" + offset(0, 0.5f, 0) +
         "\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
         "JOINT Spine\n{\n" +
         offset(0, 0.3f, 0) +
         "\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
         "JOINT Head\n{\n" +
         offset(0, 0.2f, 0) +
         "\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
         "End Site\n{\n" +
         offset(0, 0, 0) +
         "\n}\n}\n}\n"
         "JOINT LeftUpLeg\n{\n" +
         offset(0.1f, 0, 0) +
         "\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
         "JOINT LeftFoot\n{\n" +
         offset(0, -0.5f, 0) +
         "\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
         "End Site\n{\n" +
         offset(0, 0, 0.05f) +
         "\n}\n}\n}\n"
         "JOINT RightUpLeg\n{\n" +
         offset(-0.1f, 0, 0) +
         "\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
         "JOINT RightFoot\n{\n" +
         offset(0, -0.5f, 0) +
         "\nCHANNELS 3 Zrotation Xrotation Yrotation\n"
         "End Site\n{\n" +
         offset(0, 0, 0.05f) +
         "\n}\n}\n}\n"
         "}\nMOTION\nFrames: 1\nFrame Time: 0.04\n"
         "0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0\n";
}

Asset figure(float height, const Eigen::Matrix3f& to_file = Eigen::Matrix3f::Identity()) {
  return parse_bvh(figure_bvh(height, to_file), "figure.bvh");
}

Vector3f joint_position(const Clip& clip, const std::string& name) {
  return world_positions(clip)[clip.skeleton.find(name)];
}

TEST(WorldFrame, DetectsUnitsFromHeight) {
  struct Case {
    float height;
    const char* units;
  } cases[] = {{1.7f, "m"}, {170.0f, "cm"}, {67.0f, "in"}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.units);
    Asset a = figure(c.height);
    const WorldFrame wf = detect_world_frame(a, {});
    EXPECT_EQ(wf.units, c.units);
    EXPECT_NEAR(wf.standing_height_m, c.height * wf.metres_per_unit, 1e-4);
    apply_world_frame(a, wf);
    EXPECT_NEAR(joint_position(a.clips[0], "Head_end").y(), wf.standing_height_m, 1e-3);
  }
}

TEST(WorldFrame, RefusesUnknownUnitsUnlessGiven) {
  const Asset a = figure(24.0f);
  try {
    detect_world_frame(a, {});
    FAIL() << "guessed units for a 24-unit figure";
  } catch (const ImportError& e) {
    EXPECT_STREQ(e.what(),
                 "figure.bvh: height 24 units matches no known unit; give the scale with --units "
                 "METRES_PER_UNIT");
  }
  WorldFrameOptions o;
  o.metres_per_unit = 0.07;
  EXPECT_NEAR(detect_world_frame(a, o).standing_height_m, 24 * 0.07, 1e-4);
}

TEST(WorldFrame, ConvertsZUpFacingMinusXToYUpFacingZ) {
  // File axes: up +Z, forward -X, so the figure's left (up x forward) is -Y.
  Eigen::Matrix3f to_file;
  to_file.col(0) = Vector3f(0, -1, 0);
  to_file.col(1) = Vector3f(0, 0, 1);
  to_file.col(2) = Vector3f(-1, 0, 0);
  Asset a = figure(1.8f, to_file);
  const WorldFrame wf = detect_world_frame(a, {});
  EXPECT_EQ(wf.up, Axis::pos_z);
  EXPECT_EQ(wf.forward, Axis::neg_x);
  apply_world_frame(a, wf);
  const Clip& clip = a.clips[0];
  EXPECT_TRUE(joint_position(clip, "Head_end").isApprox(Vector3f(0, 1.8f, 0), 1e-4f));
  EXPECT_TRUE(joint_position(clip, "LeftFoot").isApprox(Vector3f(0.18f, 0, 0), 1e-4f));
  EXPECT_GT(joint_position(clip, "LeftFoot_end").z(), 0.0f);  // toes point forward, +Z
  EXPECT_NEAR(decompose_clip_root(clip).frames[0].frame.yaw, 0.0f, 1e-4f);
}

TEST(WorldFrame, OverridesWinOverDetection) {
  WorldFrameOptions o;
  o.up = Axis::pos_y;
  o.forward = Axis::pos_x;
  const WorldFrame wf = detect_world_frame(figure(170.0f), o);
  EXPECT_EQ(wf.forward, Axis::pos_x);
  EXPECT_TRUE(wf.axes_reason.find("given") != std::string::npos);
  o.forward = Axis::neg_y;
  EXPECT_THROW(detect_world_frame(figure(170.0f), o), ImportError);
}

TEST(WorldFrame, ParsesAxisNames) {
  EXPECT_EQ(parse_axis("+y"), Axis::pos_y);
  EXPECT_EQ(parse_axis("-Z"), Axis::neg_z);
  EXPECT_EQ(parse_axis("x"), Axis::pos_x);
  EXPECT_FALSE(parse_axis("up").has_value());
  EXPECT_EQ(axis_name(Axis::neg_x), "-X");
}

}  // namespace
}  // namespace penmime
