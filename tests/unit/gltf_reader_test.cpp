// glTF import (DESIGN §3): the shared models, hand-made fixtures whose
// expected poses are worked out below, and malformed files.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "penmime/forward_kinematics.h"
#include "penmime/pipeline/gltf.h"
#include "penmime/pipeline/import_error.h"
#include "test_support.h"

namespace penmime {
namespace {

using Eigen::Vector3f;

std::vector<Eigen::Affine3f> world_at(const Clip& clip, int frame) {
  Pose pose;
  pose.resize(clip.joint_count(), clip.has_scales());
  frame_pose(clip, frame, pose);
  std::vector<Eigen::Affine3f> world(clip.joint_count());
  forward_kinematics(clip.skeleton, pose, clip.root_parent, world);
  return world;
}

Vector3f world_position(const Clip& clip, int frame, const std::string& joint) {
  const int j = clip.skeleton.find(joint);
  EXPECT_GE(j, 0) << joint;
  return world_at(clip, frame)[j].translation();
}

const Clip& clip_named(const Asset& asset, const std::string& name) {
  for (const Clip& clip : asset.clips)
    if (clip.name == name) return clip;
  throw std::runtime_error("no clip " + name);
}

const MeshPrimitive& mesh_named(const Asset& asset, const std::string& name) {
  for (const MeshPrimitive& mesh : asset.meshes)
    if (mesh.name == name) return mesh;
  throw std::runtime_error("no mesh " + name);
}

Eigen::Quaternionf about(float degrees, const Vector3f& axis) {
  return Eigen::Quaternionf(Eigen::AngleAxisf(degrees * float(M_PI) / 180.0f, axis));
}

#define EXPECT_NEAR_VEC(actual, expected, tolerance) \
  EXPECT_LT(((actual) - (expected)).norm(), tolerance) << (actual).transpose()

// ---------------------------------------------------------------- RobotExpressive

TEST(GltfRobotExpressive, EveryAnimationIsOneClipNamedAfterIt) {
  PENMIME_SHARED_OR_SKIP(path, "gltf/RobotExpressive.glb");
  const Asset asset = read_gltf(path);
  std::vector<std::string> names;
  for (const Clip& clip : asset.clips) names.push_back(clip.name);
  EXPECT_EQ(names, (std::vector<std::string>{"Dance", "Death", "Idle", "Jump", "No", "Punch",
                                             "Running", "Sitting", "Standing", "ThumbsUp",
                                             "Walking", "WalkJump", "Wave", "Yes"}));
}

TEST(GltfRobotExpressive, ClipsAreResampledAtTheirKeyRate) {
  PENMIME_SHARED_OR_SKIP(path, "gltf/RobotExpressive.glb");
  const Asset asset = read_gltf(path);
  const Clip& walking = clip_named(asset, "Walking");
  EXPECT_EQ(walking.frame_count, 24);
  EXPECT_NEAR(walking.fps(), 24.0, 1e-9);
  EXPECT_NEAR(walking.duration(), 0.9583, 1e-4);
  // keys = 24 x duration + 1 for every animation (README): one frame per key.
  EXPECT_EQ(clip_named(asset, "Idle").frame_count, 81);
  EXPECT_EQ(clip_named(asset, "Sitting").frame_count, 11);
}

TEST(GltfRobotExpressive, SkeletonIsTheFirstSkinRootedAtBone) {
  PENMIME_SHARED_OR_SKIP(path, "gltf/RobotExpressive.glb");
  const Asset asset = read_gltf(path);
  const Skeleton& s = asset.skeleton();
  EXPECT_EQ(s.joint_count(), 43);
  EXPECT_TRUE(s.is_topologically_sorted());
  EXPECT_EQ(s.names[0], "Bone");
  EXPECT_EQ(std::set<std::string>(s.names.begin(), s.names.end()).size(), s.names.size());
  EXPECT_EQ(s.parents[s.find("Head")], s.find("Neck"));
  EXPECT_EQ(s.parents[s.find("Foot.L")], 0);  // the IK foot hangs off the root bone
}

TEST(GltfRobotExpressive, NearUnitScalesAreDroppedAndRotationsAreUnit) {
  PENMIME_SHARED_OR_SKIP(path, "gltf/RobotExpressive.glb");
  for (const Clip& clip : read_gltf(path).clips) {
    EXPECT_FALSE(clip.has_scales()) << clip.name;  // rest scales 0.9999998 and alike
    for (const Eigen::Quaternionf& q : clip.rotations) ASSERT_NEAR(q.norm(), 1.0f, 1e-5f);
  }
}

TEST(GltfRobotExpressive, RootParentIsTheArmatureTransform) {
  PENMIME_SHARED_OR_SKIP(path, "gltf/RobotExpressive.glb");
  const Asset asset = read_gltf(path);
  const Clip& clip = asset.clips.front();
  const Eigen::Matrix3f expected = 100.0f * about(-90, Vector3f::UnitX()).toRotationMatrix();
  EXPECT_TRUE(clip.root_parent.linear().isApprox(expected, 1e-5f)) << clip.root_parent.matrix();
  EXPECT_NEAR_VEC(clip.root_parent.translation(), Vector3f::Zero(), 1e-6f);
}

TEST(GltfRobotExpressive, IdleStandsThreeFileUnitsTallAlongY) {
  PENMIME_SHARED_OR_SKIP(path, "gltf/RobotExpressive.glb");
  const Asset asset = read_gltf(path);
  const Clip& idle = clip_named(asset, "Idle");
  for (int f = 0; f < idle.frame_count; ++f) {
    const std::vector<Eigen::Affine3f> world = world_at(idle, f);
    float low = INFINITY, high = -INFINITY;
    for (const Eigen::Affine3f& w : world) {
      ASSERT_TRUE(w.matrix().allFinite()) << "frame " << f;
      low = std::min(low, w.translation().y());
      high = std::max(high, w.translation().y());
    }
    // Feet on the ground, the Head joint 2.93 to 3.01 units up as the robot breathes
    // (the head mesh goes higher).
    EXPECT_NEAR(low, 0.0f, 0.05f) << "frame " << f;
    EXPECT_GT(high - low, 2.9f) << "frame " << f;
    EXPECT_LT(high - low, 3.05f) << "frame " << f;
    EXPECT_FLOAT_EQ(world[idle.skeleton.find("Head")].translation().y(), high) << "frame " << f;
  }
}

TEST(GltfRobotExpressive, KeepsEveryTrianglePrimitive) {
  PENMIME_SHARED_OR_SKIP(path, "gltf/RobotExpressive.glb");
  const Asset asset = read_gltf(path);
  ASSERT_EQ(asset.meshes.size(), 19u);
  size_t vertices = 0, indices = 0, skinned = 0;
  for (const MeshPrimitive& m : asset.meshes) {
    vertices += m.positions.size();
    indices += m.indices.size();
    EXPECT_EQ(m.normals.size(), m.positions.size()) << m.name;
    if (m.joints.empty()) {
      EXPECT_GE(m.rigid_joint, 0) << m.name;  // every rigid mesh is a child of a joint
      continue;
    }
    ++skinned;
    ASSERT_EQ(m.weights.size(), m.positions.size());
    for (size_t v = 0; v < m.joints.size(); ++v) {
      ASSERT_LT(m.joints[v].maxCoeff(), 43) << m.name;
      ASSERT_NEAR(m.weights[v].sum(), 1.0f, 1e-5f) << m.name;
    }
  }
  EXPECT_EQ(vertices, 7214u);
  EXPECT_EQ(indices, 9711u);
  EXPECT_EQ(skinned, 4u);  // Hand.R and Hand.L, two primitives each
  EXPECT_EQ(asset.inverse_bind_matrices.size(), 43u);
}

TEST(GltfRobotExpressive, RigidMeshesFollowTheirParentJoint) {
  PENMIME_SHARED_OR_SKIP(path, "gltf/RobotExpressive.glb");
  const Asset asset = read_gltf(path);
  const int head = asset.skeleton().find("Head");
  int head_primitives = 0;
  for (const MeshPrimitive& m : asset.meshes)
    if (m.name.rfind("Head", 0) == 0) {
      EXPECT_EQ(m.rigid_joint, head) << m.name;
      ++head_primitives;
    }
  EXPECT_EQ(head_primitives, 3);
}

TEST(GltfRobotExpressive, RecordsSourceAndContentHash) {
  PENMIME_SHARED_OR_SKIP(path, "gltf/RobotExpressive.glb");
  const Asset asset = read_gltf(path);
  const std::string bytes = test::file_contents(path);
  EXPECT_EQ(asset.path, path);
  EXPECT_EQ(asset.format, SourceFormat::gltf);
  EXPECT_EQ(asset.content_hash, content_hash(bytes.data(), bytes.size()));
}

// ---------------------------------------------------------------- CesiumMan

TEST(GltfCesiumMan, PerJointAnimationsMergeIntoOneClip) {
  PENMIME_SHARED_OR_SKIP(path, "gltf/CesiumMan.glb");
  const Asset asset = read_gltf(path);
  ASSERT_EQ(asset.clips.size(), 1u);
  const Clip& clip = asset.clips.front();
  EXPECT_EQ(clip.name, "animation");
  EXPECT_EQ(clip.frame_count, 49);
  EXPECT_NEAR(clip.duration(), 2.0, 1e-9);
  EXPECT_EQ(clip.joint_count(), 19);
  EXPECT_EQ(clip.skeleton.names[0], "node2");  // unnamed nodes are named by index
  // Each of the 19 animations moves its own joint: all of them move in the clip.
  for (int j = 0; j < clip.joint_count(); ++j) {
    bool moves = false;
    for (int f = 1; f < clip.frame_count; ++f)
      moves |= clip.rotation(f, j).angularDistance(clip.rotation(0, j)) > 1e-3f;
    EXPECT_TRUE(moves) << clip.skeleton.names[j];
  }
}

TEST(GltfCesiumMan, RootParentTurnsTheZUpFigureYUp) {
  PENMIME_SHARED_OR_SKIP(path, "gltf/CesiumMan.glb");
  const Asset asset = read_gltf(path);
  const Clip& clip = asset.clips.front();
  const Skeleton& s = clip.skeleton;
  for (int f = 0; f < clip.frame_count; ++f) {
    const std::vector<Eigen::Affine3f> world = world_at(clip, f);
    for (const Eigen::Affine3f& w : world) ASSERT_TRUE(w.matrix().allFinite()) << "frame " << f;
    // node20 ends the spine (the head), node6 and node10 end the legs (the feet).
    const Vector3f head = world[s.find("node20")].translation();
    const Vector3f feet =
        (world[s.find("node6")].translation() + world[s.find("node10")].translation()) / 2;
    const Vector3f up = head - feet;
    EXPECT_GT(up.y(), 0.8f) << "frame " << f;
    EXPECT_LT(up.y(), 1.2f) << "frame " << f;
    EXPECT_GT(up.normalized().y(), 0.95f) << "frame " << f;
  }
}

TEST(GltfCesiumMan, MeshIsSkinnedToTheSkeleton) {
  PENMIME_SHARED_OR_SKIP(path, "gltf/CesiumMan.glb");
  const Asset asset = read_gltf(path);
  ASSERT_EQ(asset.meshes.size(), 1u);
  const MeshPrimitive& m = asset.meshes.front();
  EXPECT_EQ(m.name, "Cesium_Man");
  EXPECT_EQ(m.positions.size(), 3273u);
  EXPECT_EQ(m.indices.size(), 14016u);
  ASSERT_EQ(m.joints.size(), m.positions.size());
  for (size_t v = 0; v < m.joints.size(); ++v) {
    ASSERT_LT(m.joints[v].maxCoeff(), 19);
    ASSERT_NEAR(m.weights[v].sum(), 1.0f, 1e-5f);
  }
  EXPECT_EQ(asset.inverse_bind_matrices.size(), 19u);
}

// The Draco-compressed CesiumMan (KHR_draco_mesh_compression, a .gltf with
// its bin) is the same figure as the .glb: the same skeleton and clip, and a
// skinned mesh whose triangles, decoded, lie on the .glb's (Draco quantises
// positions to 14 bits: well under a millimetre on this 1.5 m figure).
TEST(GltfCesiumMan, DracoCompressedFileIsTheSameFigure) {
  PENMIME_SHARED_OR_SKIP(plain_path, "gltf/CesiumMan.glb");
  PENMIME_SHARED_OR_SKIP(draco_path, "gltf/CesiumMan-draco/CesiumMan.gltf");
  const Asset plain = read_gltf(plain_path), draco = read_gltf(draco_path);
  ASSERT_EQ(draco.clips.size(), 1u);
  const Clip &a = plain.clips.front(), &b = draco.clips.front();
  ASSERT_EQ(b.joint_count(), a.joint_count());
  ASSERT_EQ(b.frame_count, a.frame_count);
  EXPECT_EQ(b.skeleton.parents, a.skeleton.parents);
  for (int f = 0; f < a.frame_count; f += 6) {
    const std::vector<Eigen::Affine3f> wa = world_at(a, f), wb = world_at(b, f);
    for (int j = 0; j < a.joint_count(); ++j)
      EXPECT_LT((wa[j].translation() - wb[j].translation()).norm(), 1e-5f) << "frame " << f;
  }
  ASSERT_EQ(draco.meshes.size(), 1u);
  const MeshPrimitive &m = draco.meshes.front(), &ref = plain.meshes.front();
  EXPECT_EQ(m.indices.size(), ref.indices.size());
  // The encoder split the vertices along seams: 3273 decode as 3572.
  ASSERT_GE(m.positions.size(), ref.positions.size());
  ASSERT_EQ(m.normals.size(), m.positions.size());
  ASSERT_EQ(m.joints.size(), m.positions.size());
  ASSERT_EQ(m.weights.size(), m.positions.size());
  EXPECT_EQ(draco.inverse_bind_matrices.size(), plain.inverse_bind_matrices.size());
  // Draco reorders the vertices: each decoded one is matched to the nearest
  // of the .glb's, and must carry that vertex's joints and weights.
  float worst = 0, worst_weight = 0;
  size_t same_joints = 0;
  for (size_t v = 0; v < m.positions.size(); ++v) {
    size_t nearest = 0;
    float best = INFINITY;
    for (size_t r = 0; r < ref.positions.size(); ++r)
      if (const float d = (ref.positions[r] - m.positions[v]).squaredNorm(); d < best)
        best = d, nearest = r;
    worst = std::max(worst, std::sqrt(best));
    worst_weight =
        std::max(worst_weight, (m.weights[v] - ref.weights[nearest]).cwiseAbs().maxCoeff());
    same_joints += m.joints[v] == ref.joints[nearest];
  }
  EXPECT_LT(worst, 1e-3f) << "m";
  EXPECT_LT(worst_weight, 0.01f);
  // Vertices on a seam share a position but not their joints' order.
  EXPECT_GT(same_joints, m.positions.size() * 95 / 100);
  std::cout << "[ draco ] farthest vertex " << worst * 1000 << " mm, weights within "
            << worst_weight << ", joints alike on " << same_joints << " of " << m.positions.size()
            << "\n";
}

// The same Draco file packed as one GLB (its buffer the BIN chunk, its
// texture left out) reads as the .gltf does.
TEST(GltfCesiumMan, DracoCompressedGlbReadsAsItsGltf) {
  PENMIME_SHARED_OR_SKIP(path, "gltf/CesiumMan-draco/CesiumMan.gltf");
  nlohmann::json doc = nlohmann::json::parse(test::file_contents(path));
  std::string binary = test::file_contents(std::filesystem::path(path).parent_path() /
                                           doc["buffers"][0]["uri"].get<std::string>());
  doc["buffers"][0].erase("uri");
  doc.erase("images");
  doc.erase("textures");
  for (nlohmann::json& m : doc["materials"]) m["pbrMetallicRoughness"].erase("baseColorTexture");
  std::string text = doc.dump();
  text.resize((text.size() + 3) / 4 * 4, ' ');
  binary.resize((binary.size() + 3) / 4 * 4, '\0');
  const auto u32 = [](size_t v) {
    std::string b(4, '\0');
    for (int k = 0; k < 4; ++k) b[k] = char((v >> (8 * k)) & 0xff);
    return b;
  };
  const std::string chunks =
      u32(text.size()) + "JSON" + text + u32(binary.size()) + std::string("BIN\0", 4) + binary;
  const std::filesystem::path glb = test::fresh_test_dir("draco-glb") / "cesium.glb";
  std::ofstream(glb, std::ios::binary) << "glTF" << u32(2) << u32(12 + chunks.size()) << chunks;
  const Asset from_glb = read_gltf(glb.string()), from_gltf = read_gltf(path);
  ASSERT_EQ(from_glb.meshes.size(), 1u);
  EXPECT_EQ(from_glb.meshes[0].positions, from_gltf.meshes[0].positions);
  EXPECT_EQ(from_glb.meshes[0].indices, from_gltf.meshes[0].indices);
  ASSERT_EQ(from_glb.clips[0].rotations.size(), from_gltf.clips[0].rotations.size());
  for (size_t k = 0; k < from_glb.clips[0].rotations.size(); ++k)
    ASSERT_EQ(from_glb.clips[0].rotations[k].coeffs(), from_gltf.clips[0].rotations[k].coeffs());
}

// ---------------------------------------------------------------- cubic_rotation.gltf
//
// Root -> Child -> Tip, one unit apart along +Y, under a non-joint node at
// x = 10. Animation "Swing" (see the key values in the fixture):
//   Root rotation, CUBICSPLINE, keys t = 0, 1: identity -> 90 deg about Z, zero
//     tangents;
//   Child translation, STEP, keys t = 0, 0.1, 0.35, 0.6, 1: y = 1, 2, 3, 4, 5;
//   Tip translation, CUBICSPLINE, keys t = 0, 0.5: (0,1,0) with out-tangent
//     (2,0,0) -> (1,1,0) with in-tangent 0;
//   a 2 s translation of the non-joint node, which the importer ignores.
// The densest sampler has 4 keys per second, so frames are 0.25 s apart.

// Cubic Hermite basis of the glTF specification (Appendix C).
float h00(float u) {
  return 2 * u * u * u - 3 * u * u + 1;
}
float h10(float u) {
  return u * u * u - 2 * u * u + u;
}
float h01(float u) {
  return -2 * u * u * u + 3 * u * u;
}

// Root rotation at time t: with zero tangents p(u) = h00 q0 + h01 q1, normalised.
Eigen::Quaternionf expected_root(float t) {
  const Eigen::Vector4f q0(0, 0, 0, 1), q1 = about(90, Vector3f::UnitZ()).coeffs();
  const Eigen::Vector4f p = h00(t) * q0 + h01(t) * q1;  // keys 1 s apart: u = t
  return Eigen::Quaternionf(p.w(), p.x(), p.y(), p.z()).normalized();
}

// Tip translation for t in [0, 0.5]: tangents scale by the key interval dt.
Vector3f expected_tip(float t) {
  const float dt = 0.5f, u = t / dt;
  return h00(u) * Vector3f(0, 1, 0) + h10(u) * dt * Vector3f(2, 0, 0) + h01(u) * Vector3f(1, 1, 0);
}

TEST(GltfCubicSpline, ResamplesAtTheDensestKeyRate) {
  const Asset asset = read_gltf(test::fixture("cubic_rotation.gltf"));
  ASSERT_EQ(asset.clips.size(), 1u);
  const Clip& clip = asset.clips.front();
  EXPECT_EQ(clip.name, "Swing");
  EXPECT_NEAR(clip.fps(), 4.0, 1e-9);
  EXPECT_EQ(clip.frame_count, 5);  // 1 s: the non-joint node's 2 s channel is ignored
  EXPECT_NEAR_VEC(clip.root_parent.translation(), Vector3f(10, 0, 0), 1e-6f);
  EXPECT_TRUE(asset.meshes.empty());
}

TEST(GltfCubicSpline, WorldPositionsFollowTheHermiteCurves) {
  const Asset asset = read_gltf(test::fixture("cubic_rotation.gltf"));
  const Clip& clip = asset.clips.front();
  const Vector3f origin(10, 0, 0);
  struct Expected {
    int frame;
    float child_y;  // STEP: the last key at or before the frame's time
    Vector3f tip;
  };
  for (const Expected& e : {Expected{1, 2, expected_tip(0.25f)}, Expected{2, 3, Vector3f(1, 1, 0)},
                            Expected{3, 4, Vector3f(1, 1, 0)}, Expected{4, 5, Vector3f(1, 1, 0)}}) {
    const float t = e.frame * 0.25f;
    const Eigen::Quaternionf root = expected_root(t);
    const Vector3f child = origin + root * Vector3f(0, e.child_y, 0);
    SCOPED_TRACE("frame " + std::to_string(e.frame));
    EXPECT_NEAR_VEC(world_position(clip, e.frame, "Root"), origin, 1e-4f);
    EXPECT_NEAR_VEC(world_position(clip, e.frame, "Child"), child, 1e-4f);
    EXPECT_NEAR_VEC(world_position(clip, e.frame, "Tip"), child + root * e.tip, 1e-4f);
  }
}

TEST(GltfCubicSpline, SplineIsNotSlerpNorLinear) {
  const Asset asset = read_gltf(test::fixture("cubic_rotation.gltf"));
  const Clip& clip = asset.clips.front();
  // Smoothstep at u = 0.25 turns the root 13.2 deg where slerp would give 22.5.
  EXPECT_NEAR(clip.rotation(1, 0).angularDistance(Eigen::Quaternionf::Identity()) * 180 / M_PI,
              13.2, 0.1);
  // Tip at u = 0.5 of its segment: x = 0.5 + 0.125 * 0.5 * 2 = 0.625 (linear: 0.5).
  EXPECT_NEAR(clip.translation(1, 2).x(), 0.625f, 1e-5f);
}

// ---------------------------------------------------------------- folded_node.gltf
//
// Hips -> Offset (not a joint: +1 Y, 90 deg about X) -> Spine (+1 Y) -> Neck
// (+0.5 Y). Two unnamed animations, 1 s (Hips turns 90 deg about Y) and 0.5 s
// (Spine's translation goes from (0,1,0) to (0,2,0)).

TEST(GltfFolding, NonJointNodeFoldsIntoTheChildJoint) {
  const Asset asset = read_gltf(test::fixture("folded_node.gltf"));
  const Skeleton& s = asset.skeleton();
  EXPECT_EQ(s.names, (std::vector<std::string>{"Hips", "Spine", "Neck"}));
  EXPECT_EQ(s.parents, (std::vector<int>{-1, 0, 1}));
  // Offset's (0,1,0) plus its rotation applied to Spine's (0,1,0).
  EXPECT_NEAR_VEC(s.rest_offsets[1], Vector3f(0, 1, 1), 1e-6f);
  EXPECT_NEAR_VEC(s.rest_offsets[2], Vector3f(0, 0.5f, 0), 1e-6f);
}

TEST(GltfFolding, UnnamedAnimationsOfDifferentLengthStaySeparate) {
  const Asset asset = read_gltf(test::fixture("folded_node.gltf"));
  ASSERT_EQ(asset.clips.size(), 2u);
  EXPECT_EQ(asset.clips[0].name, "animation0");
  EXPECT_EQ(asset.clips[1].name, "animation1");
  EXPECT_NEAR(asset.clips[0].duration(), 1.0, 1e-9);
  EXPECT_NEAR(asset.clips[1].duration(), 0.5, 1e-9);
}

TEST(GltfFolding, FoldedTransformAppliesToAnimatedValues) {
  const Asset asset = read_gltf(test::fixture("folded_node.gltf"));
  const Clip& turn = asset.clips[0];
  const int last = turn.frame_count - 1;
  // Hips turned 90 deg about Y: (0,1,1) -> (1,1,0); Neck is 0.5 along Spine's
  // rotated +Y, which Offset turned to +Z and the Hips to +X.
  EXPECT_NEAR_VEC(world_position(turn, last, "Spine"), Vector3f(1, 1, 0), 1e-5f);
  EXPECT_NEAR_VEC(world_position(turn, last, "Neck"), Vector3f(1.5f, 1, 0), 1e-5f);
  const Clip& stretch = asset.clips[1];
  // Spine's animated (0,2,0) goes through Offset too: (0,1,0) + (0,0,2).
  EXPECT_NEAR_VEC(world_position(stretch, stretch.frame_count - 1, "Spine"), Vector3f(0, 1, 2),
                  1e-5f);
  EXPECT_NEAR_VEC(world_position(stretch, stretch.frame_count - 1, "Neck"), Vector3f(0, 1, 2.5f),
                  1e-5f);
}

// ---------------------------------------------------------------- skinned_mesh.gltf
//
// An unnamed root with two children both named "Arm" (+1 X and -1 X); the skin
// lists its joints child first (nodes 1, 2, 0) with inverse bind matrices
// translate(-1), translate(-2), translate(-3). "Body" is skinned; "Hand" sits on
// a non-joint node 0.5 along X under the first Arm. No animation.

TEST(GltfSkinning, SkeletonPutsParentsFirstAndNamesJointsUniquely) {
  const Asset asset = read_gltf(test::fixture("skinned_mesh.gltf"));
  const Skeleton& s = asset.skeleton();
  EXPECT_EQ(s.names, (std::vector<std::string>{"node0", "Arm", "Arm_2"}));
  EXPECT_EQ(s.parents, (std::vector<int>{-1, 0, 0}));
}

TEST(GltfSkinning, FileWithoutAnimationGivesOneRestFrame) {
  const Asset asset = read_gltf(test::fixture("skinned_mesh.gltf"));
  ASSERT_EQ(asset.clips.size(), 1u);
  const Clip& rest = asset.clips.front();
  EXPECT_EQ(rest.name, "rest");
  EXPECT_EQ(rest.frame_count, 1);
  EXPECT_NEAR_VEC(rest.translation(0, 1), Vector3f(1, 0, 0), 1e-6f);
  EXPECT_NEAR_VEC(rest.translation(0, 2), Vector3f(-1, 0, 0), 1e-6f);
}

TEST(GltfSkinning, InverseBindMatricesFollowSkeletonOrder) {
  const Asset asset = read_gltf(test::fixture("skinned_mesh.gltf"));
  ASSERT_EQ(asset.inverse_bind_matrices.size(), 3u);
  EXPECT_FLOAT_EQ(asset.inverse_bind_matrices[0](0, 3), -3);  // node 0 is the skin's joint 2
  EXPECT_FLOAT_EQ(asset.inverse_bind_matrices[1](0, 3), -1);
  EXPECT_FLOAT_EQ(asset.inverse_bind_matrices[2](0, 3), -2);
}

TEST(GltfSkinning, JointsAreRemappedAndWeightsNormalised) {
  const Asset asset = read_gltf(test::fixture("skinned_mesh.gltf"));
  ASSERT_EQ(asset.meshes.size(), 2u);  // Hand's LINES primitive is not a triangle mesh
  const MeshPrimitive& body = mesh_named(asset, "Body");
  EXPECT_EQ(body.indices, (std::vector<uint32_t>{0, 1, 2}));  // generated: no indices in the file
  EXPECT_TRUE(body.normals.empty());
  ASSERT_EQ(body.joints.size(), 3u);
  using J = Eigen::Matrix<uint16_t, 4, 1>;
  // Skin joints 0, 1, 2 are skeleton joints 1, 2, 0.
  EXPECT_EQ(body.joints[0], J(1, 1, 1, 1));
  EXPECT_EQ(body.joints[1], J(2, 0, 1, 1));
  EXPECT_EQ(body.joints[2], J(0, 2, 1, 1));
  EXPECT_NEAR_VEC(body.weights[0], Eigen::Vector4f(1, 0, 0, 0), 1e-6f);
  EXPECT_NEAR_VEC(body.weights[1], Eigen::Vector4f(128 / 255.0f, 127 / 255.0f, 0, 0), 1e-6f);
  EXPECT_NEAR_VEC(body.weights[2], Eigen::Vector4f(0.5f, 0.5f, 0, 0), 1e-6f);  // 200/255 rescaled
}

TEST(GltfSkinning, RigidMeshFollowsItsNearestJoint) {
  const Asset asset = read_gltf(test::fixture("skinned_mesh.gltf"));
  const MeshPrimitive& hand = mesh_named(asset, "Hand.0");  // the mesh's first primitive
  EXPECT_EQ(hand.rigid_joint, 1);
  EXPECT_TRUE(hand.joints.empty());
  EXPECT_TRUE(hand.bind.isApprox(Eigen::Affine3f(Eigen::Translation3f(0.5f, 0, 0))));
  EXPECT_EQ(hand.indices, (std::vector<uint32_t>{2, 1, 0}));
  EXPECT_EQ(hand.normals.size(), 3u);
}

// ---------------------------------------------------------------- malformed files

struct BadFile {
  std::string name;
  std::string expected;  // with $FILE for the path
};

std::vector<BadFile> gltf_manifest_entries() {
  std::ifstream in(test::fixture("bad/manifest.tsv"));
  std::vector<BadFile> out;
  for (std::string line; std::getline(in, line);) {
    const size_t tab = line.find('\t');
    if (tab == std::string::npos) continue;
    const std::string name = line.substr(0, tab);
    const std::string ext = std::filesystem::path(name).extension().string();
    if (ext == ".gltf" || ext == ".glb") out.push_back({name, line.substr(tab + 1)});
  }
  return out;
}

std::string with_path(std::string expected, const std::string& path) {
  const size_t at = expected.find("$FILE");
  if (at != std::string::npos) expected.replace(at, 5, path);
  return expected;
}

TEST(GltfBadFiles, EachFailsWithItsManifestMessage) {
  const std::vector<BadFile> entries = gltf_manifest_entries();
  EXPECT_GE(entries.size(), 8u);
  for (const BadFile& entry : entries) {
    const std::string path = test::fixture("bad/" + entry.name);
    try {
      read_gltf(path);
      ADD_FAILURE() << entry.name << " was accepted";
    } catch (const ImportError& e) {
      EXPECT_EQ(e.what(), with_path(entry.expected, path)) << entry.name;
    }
  }
}

TEST(GltfBadFiles, MissingFileNamesThePathAndTheReason) {
  const std::string path = test::fixture("bad/does_not_exist.glb");
  try {
    read_gltf(path);
    ADD_FAILURE() << "no error";
  } catch (const ImportError& e) {
    EXPECT_EQ(e.what(), path + ": no such file");
  }
}

// Every prefix of a real GLB is a truncated file: refused, never a crash or an
// out-of-bounds read (run under PENMIME_SANITIZE to see the latter).
TEST(GltfBadFiles, TruncatedRealFileIsRefused) {
  PENMIME_SHARED_OR_SKIP(path, "gltf/CesiumMan.glb");
  const std::string bytes = test::file_contents(path);
  const std::filesystem::path cut = std::filesystem::temp_directory_path() /
                                    ("penmime-gltf-cut-" + std::to_string(::getpid()) + ".glb");
  for (size_t size : {size_t(0), size_t(11), size_t(20), size_t(1000), bytes.size() / 2,
                      bytes.size() - 4, bytes.size() - 1}) {
    std::ofstream(cut, std::ios::binary).write(bytes.data(), std::streamsize(size));
    EXPECT_THROW(read_gltf(cut.string()), ImportError) << size << " bytes";
  }
  std::filesystem::remove(cut);
}

}  // namespace
}  // namespace penmime
