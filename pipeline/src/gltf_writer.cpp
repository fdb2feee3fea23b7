#include "penmime/pipeline/gltf_writer.h"

#include <tiny_gltf.h>

#include <cstring>
#include <sstream>
#include <stdexcept>

#include "penmime/forward_kinematics.h"
#include "penmime/pipeline/file_write.h"

namespace penmime {
namespace {

// Appends `count` values of `components` floats as an accessor; returns its index.
int add_floats(tinygltf::Model& model, const float* data, size_t count, int type, int components) {
  std::vector<unsigned char>& bytes = model.buffers[0].data;
  const size_t offset = bytes.size();
  bytes.resize(offset + count * components * sizeof(float));
  std::memcpy(bytes.data() + offset, data, count * components * sizeof(float));
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = offset;
  view.byteLength = count * components * sizeof(float);
  model.bufferViews.push_back(view);
  tinygltf::Accessor accessor;
  accessor.bufferView = int(model.bufferViews.size() - 1);
  accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  accessor.count = count;
  accessor.type = type;
  model.accessors.push_back(accessor);
  return int(model.accessors.size() - 1);
}

void add_skeleton(tinygltf::Model& model, const Skeleton& s) {
  std::vector<int> children_of_scene;
  for (int j = 0; j < s.joint_count(); ++j) {
    tinygltf::Node node;
    node.name = s.names[j];
    const Eigen::Vector3f& t = s.rest_offsets[j];
    node.translation = {t.x(), t.y(), t.z()};
    model.nodes.push_back(node);
    if (s.parents[j] < 0)
      children_of_scene.push_back(j);
    else
      model.nodes[s.parents[j]].children.push_back(j);
  }
  model.scenes.push_back({});
  model.scenes[0].nodes = children_of_scene;
  model.defaultScene = 0;
}

// A skin over every joint; its inverse bind matrices are those of the rest pose.
void add_skin(tinygltf::Model& model, const Skeleton& s) {
  Pose rest;
  rest.resize(s.joint_count(), false);
  for (int j = 0; j < s.joint_count(); ++j) rest.translations[j] = s.rest_offsets[j];
  std::vector<Eigen::Affine3f> world(s.joint_count());
  forward_kinematics(s, rest, Eigen::Affine3f::Identity(), world);
  std::vector<float> inverse_binds;
  for (const Eigen::Affine3f& w : world) {
    const Eigen::Matrix4f m = w.inverse().matrix();  // column-major, as glTF stores it
    inverse_binds.insert(inverse_binds.end(), m.data(), m.data() + 16);
  }
  tinygltf::Skin skin;
  for (int j = 0; j < s.joint_count(); ++j) skin.joints.push_back(j);
  skin.inverseBindMatrices =
      add_floats(model, inverse_binds.data(), world.size(), TINYGLTF_TYPE_MAT4, 16);
  model.skins.push_back(skin);
}

void add_animation(tinygltf::Model& model, const Clip& clip) {
  std::vector<float> times(clip.frame_count);
  for (int f = 0; f < clip.frame_count; ++f) times[f] = float(f * clip.frame_time);
  const int input = add_floats(model, times.data(), times.size(), TINYGLTF_TYPE_SCALAR, 1);
  model.accessors[input].minValues = {0.0};
  model.accessors[input].maxValues = {double(times.back())};
  tinygltf::Animation animation;
  animation.name = clip.name;
  for (int j = 0; j < clip.joint_count(); ++j) {
    std::vector<float> rotations, translations;
    for (int f = 0; f < clip.frame_count; ++f) {
      const Eigen::Quaternionf& q = clip.rotation(f, j);
      rotations.insert(rotations.end(), {q.x(), q.y(), q.z(), q.w()});
      const Eigen::Vector3f& t = clip.translation(f, j);
      translations.insert(translations.end(), {t.x(), t.y(), t.z()});
    }
    const int r = add_floats(model, rotations.data(), clip.frame_count, TINYGLTF_TYPE_VEC4, 4);
    const int t = add_floats(model, translations.data(), clip.frame_count, TINYGLTF_TYPE_VEC3, 3);
    for (const auto& [output, path] : {std::pair{r, "rotation"}, {t, "translation"}}) {
      tinygltf::AnimationSampler sampler;
      sampler.input = input;
      sampler.output = output;
      sampler.interpolation = "LINEAR";
      animation.samplers.push_back(sampler);
      tinygltf::AnimationChannel channel;
      channel.sampler = int(animation.samplers.size() - 1);
      channel.target_node = j;
      channel.target_path = path;
      animation.channels.push_back(channel);
    }
  }
  model.animations.push_back(animation);
}

}  // namespace

std::string format_glb(const Clip& clip) {
  if (clip.frame_count < 1) throw std::invalid_argument("format_glb: the clip has no frames");
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "penmime";
  model.buffers.resize(1);
  add_skeleton(model, clip.skeleton);
  add_skin(model, clip.skeleton);
  add_animation(model, clip);
  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, out, false, true))
    throw std::runtime_error("format_glb: tinygltf could not write the model");
  return out.str();
}

void write_glb(const Clip& clip, const std::string& path) {
  write_file_atomically(path, format_glb(clip));
}

}  // namespace penmime
