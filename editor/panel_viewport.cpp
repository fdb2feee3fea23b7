// The 3D viewport: the current clip's pose at the current frame, with
// Blender-like navigation (orbit: LMB or Alt+LMB, pan: MMB or Shift+LMB,
// zoom: wheel, F frames the figure).

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "panels.h"
#include "penmime/forward_kinematics.h"
#include "penmime/pipeline/leg_joints.h"

namespace penmime::editor {
namespace {

// The ankle and toe of each planted foot at `frame`, drawn in the contact colour.
std::vector<bool> planted_joints(const Skeleton& skeleton, const std::vector<FootContact>& contacts,
                                 int frame) {
  std::vector<bool> out(skeleton.joint_count(), false);
  std::array<Leg, 2> legs;
  try {
    legs = find_legs(skeleton);
  } catch (const std::runtime_error&) {
    return out;  // no legs by name: nothing to highlight
  }
  for (const FootContact& c : contacts)
    if (frame >= c.first_frame && frame <= c.last_frame)
      for (int j : {legs[int(c.foot)].ankle, legs[int(c.foot)].toe})
        if (j >= 0) out[j] = true;
  return out;
}

FigureDrawing figure_at(EditorState& state) {
  FigureDrawing out;
  const ClipRecord* record = current_clip(state);
  if (!record) return out;
  const Clip& clip = state.document->clip(record->id);
  Pose pose;
  pose.resize(clip.joint_count(), clip.has_scales());
  sample_clip(clip, state.frame * clip.frame_time, pose);
  std::vector<Eigen::Affine3f> world(clip.joint_count());
  forward_kinematics(clip.skeleton, pose, clip.root_parent, world);
  for (const Eigen::Affine3f& w : world) out.joints.push_back(w.translation());
  out.parents = clip.skeleton.parents;
  // A joint whose translation is animated (Bandai's Hips under a static
  // joint_Root) hangs freely from its parent: the offset is no bone.
  const int f = std::clamp(static_cast<int>(std::round(state.frame)), 0, clip.frame_count - 1);
  for (int j = 1; j < clip.joint_count(); ++j)
    if ((clip.translation(f, j) - clip.skeleton.rest_offsets[j]).norm() > 0.01f)
      out.parents[j] = -1;
  const auto contacts = state.document->contents().contacts.find(record->id);
  if (contacts != state.document->contents().contacts.end())
    out.highlighted =
        planted_joints(clip.skeleton, contacts->second, static_cast<int>(std::round(state.frame)));
  return out;
}

void navigate(EditorState& state, const FigureDrawing& figure, float height) {
  const ImGuiIO& io = ImGui::GetIO();
  if (ImGui::IsItemActive()) {
    const bool pan_drag = ImGui::IsMouseDragging(ImGuiMouseButton_Middle) ||
                          (io.KeyShift && ImGui::IsMouseDragging(ImGuiMouseButton_Left));
    if (pan_drag)
      pan(state.camera, io.MouseDelta.x, io.MouseDelta.y, height);
    else if (ImGui::IsMouseDragging(ImGuiMouseButton_Left))
      orbit(state.camera, io.MouseDelta.x, io.MouseDelta.y);
  }
  if (ImGui::IsItemHovered() && io.MouseWheel != 0) zoom(state.camera, io.MouseWheel);
  if (ImGui::IsWindowFocused() && ImGui::IsKeyPressed(GLFW_KEY_F)) state.frame_figure = true;
  if (state.frame_figure && !figure.joints.empty()) {
    frame_points(state.camera, figure.joints);
    state.frame_figure = false;
  } else if (state.follow && !figure.joints.empty()) {
    // Follow over the ground only, so that jumps and crouches stay readable.
    Eigen::Vector3f centre = Eigen::Vector3f::Zero();
    for (const Eigen::Vector3f& p : figure.joints) centre += p;
    centre /= float(figure.joints.size());
    state.camera.target.x() = centre.x();
    state.camera.target.z() = centre.z();
  }
}

}  // namespace

void viewport_panel(EditorState& state, Renderer& renderer) {
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::Begin("Viewport");
  ImGui::PopStyleVar();
  const ImVec2 size = ImGui::GetContentRegionAvail();
  const int width = std::max(int(size.x), 16), height = std::max(int(size.y), 16);
  const FigureDrawing figure = figure_at(state);
  const ImVec2 corner = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("view", ImVec2(float(width), float(height)),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonMiddle);
  navigate(state, figure, float(height));
  const GLuint texture = renderer.render(state.camera, figure, width, height);
  // The offscreen image is bottom-up: flip it with the texture coordinates.
  ImGui::GetWindowDrawList()->AddImage(
      reinterpret_cast<ImTextureID>(static_cast<intptr_t>(texture)), corner,
      ImVec2(corner.x + width, corner.y + height), ImVec2(0, 1), ImVec2(1, 0));
  ImGui::SetCursorScreenPos(ImVec2(corner.x + 8, corner.y + 6));
  ImGui::Checkbox("follow", &state.follow);
  ImGui::SameLine();
  ImGui::TextDisabled("LMB orbit  MMB/Shift pan  wheel zoom  F frame");
  ImGui::End();
}

}  // namespace penmime::editor
