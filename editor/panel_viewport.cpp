// The 3D viewport: the pen preview's figure, or the current clip's pose at
// the current frame, navigated as in Blender: MMB orbits, Shift+MMB pans,
// Ctrl+MMB or the wheel zooms (LMB stands for MMB), numpad 1 / 3 / 7 look
// from the front, the right and the top, Home frames the figure and the
// origin, F the figure. While the mouse is the preview's pen, its buttons and
// wheel belong to the pen and the same navigation needs Alt.

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "panels.h"
#include "pen_gizmos.h"
#include "pen_input.h"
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
  out.world = std::move(world);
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

// The preview figure's joints in the world, its planted feet highlighted.
FigureDrawing preview_figure(const Figure& figure) {
  FigureDrawing out;
  const MotionSet& set = figure.motion_set();
  for (const Eigen::Affine3f& w : figure.world_transforms()) out.joints.push_back(w.translation());
  out.world.assign(figure.world_transforms().begin(), figure.world_transforms().end());
  out.parents = set.skeleton.parents;
  // The joints above the pelvis (a static root at the origin) are no bones of the figure.
  for (int j = set.skeleton.parents[set.pelvis]; j >= 0; j = set.skeleton.parents[j])
    out.parents[j] = -1;
  out.parents[set.pelvis] = -1;
  out.highlighted.assign(out.joints.size(), false);
  const std::array<bool, 2> contacts = figure.contacts();
  for (int foot = 0; foot < 2; ++foot)
    if (contacts[foot])
      for (int j : {set.legs[foot].ankle, set.legs[foot].toe})
        if (j >= 0) out.highlighted[j] = true;
  return out;
}

// Called by the ImGui renderer in its place among the draw commands.
void draw_scene(const ImDrawList*, const ImDrawCmd* command) {
  static_cast<Renderer*>(command->UserCallbackData)->draw_queued();
}

bool mouse_is_pen(const EditorState& state) {
  return state.preview.active && state.preview.source == PenSource::mouse &&
         state.preview.preview.figure();
}

// While the mouse is the pen: a gesture begun in the view holds the pen on
// the tablet; deltas and wheel add up until the next preview update.
void mouse_pen_input(EditorState& state, bool navigating) {
  const ImGuiIO& io = ImGui::GetIO();
  MouseInput& in = state.preview.mouse_input;
  const bool active = ImGui::IsItemActive() && !navigating;
  in.left = active && io.MouseDown[ImGuiMouseButton_Left];
  in.middle = active && io.MouseDown[ImGuiMouseButton_Middle];
  in.right = active && io.MouseDown[ImGuiMouseButton_Right];
  if (active) in.dx += io.MouseDelta.x, in.dy += io.MouseDelta.y;
  if (ImGui::IsItemHovered() && !io.KeyAlt && !io.KeyCtrl) in.wheel += io.MouseWheel;
  in.aim.reset();
  const Figure& figure = *state.preview.preview.figure();
  if (figure.pen().mode != PenMode::absolute || navigating ||
      !(ImGui::IsItemHovered() || ImGui::IsItemActive()))
    return;
  const ImVec2 lo = ImGui::GetItemRectMin(), size = ImGui::GetItemRectSize();
  const Eigen::Vector2f ndc(2 * (io.MousePos.x - lo.x) / size.x - 1,
                            1 - 2 * (io.MousePos.y - lo.y) / size.y);
  if (const auto floor = floor_under(state.camera, size.x / std::max(size.y, 1.0f), ndc))
    in.aim = figure.tablet_point_over(*floor);
}

// Numpad views and framing keys, while the mouse is over the view.
void view_keys(EditorState& state, const FigureDrawing& figure) {
  if (!ImGui::IsItemHovered() || ImGui::GetIO().WantTextInput) return;
  Camera& c = state.camera;
  if (ImGui::IsKeyPressed(GLFW_KEY_KP_1, false)) c.yaw = 0, c.pitch = 0;  // front: facing us
  if (ImGui::IsKeyPressed(GLFW_KEY_KP_3, false)) c.yaw = float(M_PI / 2), c.pitch = 0;
  if (ImGui::IsKeyPressed(GLFW_KEY_KP_7, false)) c.pitch = 1.5f;  // top
  if (ImGui::IsKeyPressed(GLFW_KEY_F, false)) state.frame_figure = true;
  PenPreview& preview = state.preview.preview;
  if (ImGui::IsKeyPressed(GLFW_KEY_M, false) && state.preview.active && preview.figure())
    preview.set_pen_mode(preview.pen_mode() == PenMode::relative ? PenMode::absolute
                                                                 : PenMode::relative);
  if (ImGui::IsKeyPressed(GLFW_KEY_HOME, false) && !figure.joints.empty()) {
    std::vector<Eigen::Vector3f> all = figure.joints;
    all.push_back(Eigen::Vector3f::Zero());
    frame_points(c, all);
  }
}

void navigate(EditorState& state, const FigureDrawing& figure, float height) {
  const ImGuiIO& io = ImGui::GetIO();
  const bool pen = mouse_is_pen(state);
  // The pen owns the plain buttons and the wheel; Alt (or Ctrl for the wheel) navigates.
  const bool navigating = !pen || io.KeyAlt;
  if (pen) mouse_pen_input(state, io.KeyAlt);
  const bool dragging = ImGui::IsMouseDragging(ImGuiMouseButton_Middle) ||
                        ImGui::IsMouseDragging(ImGuiMouseButton_Left);
  if (ImGui::IsItemActive() && navigating && dragging) {
    if (io.KeyShift)
      pan(state.camera, io.MouseDelta.x, io.MouseDelta.y, height);
    else if (io.KeyCtrl)
      zoom(state.camera, -io.MouseDelta.y * 0.05f);  // drag up: closer
    else
      orbit(state.camera, io.MouseDelta.x, io.MouseDelta.y);
  }
  if (ImGui::IsItemHovered() && io.MouseWheel != 0 && (!pen || io.KeyAlt || io.KeyCtrl))
    zoom(state.camera, io.MouseWheel);
  view_keys(state, figure);
  if (state.frame_figure && !figure.joints.empty()) {
    frame_points(state.camera,
                 figure.mesh ? posed_bounds(*figure.mesh, figure.world) : figure.joints);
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

// Pen preview or clip playback, the pen source, follow, and how to navigate.
void toolbar(EditorState& state) {
  const float left = ImGui::GetCursorPosX();
  PreviewState& p = state.preview;
  int mode = p.active ? 0 : 1;
  bool changed = ImGui::RadioButton("Pen preview", &mode, 0);
  name_item(state.widgets, "Viewport/Pen preview");
  ImGui::SameLine();
  changed |= ImGui::RadioButton("Clips", &mode, 1);
  name_item(state.widgets, "Viewport/Clips");
  if (changed) set_preview(state, mode == 0);
  ImGui::SameLine();
  if (p.active) {
    int source = int(p.source);
    ImGui::SetNextItemWidth(100);
    if (combo(state.widgets, "Viewport/source", "##source", &source, kPenSourceNames))
      choose_source(state, PenSource(source));
    ImGui::SameLine();
  }
  if (state.document && state.document->mesh()) {
    ImGui::Checkbox("mesh", &state.show_mesh);  // off: the skeleton's capsules
    name_item(state.widgets, "Viewport/mesh");
    ImGui::SameLine();
  }
  ImGui::Checkbox("follow", &state.follow);
  name_item(state.widgets, "Viewport/follow");
  const bool absolute = p.preview.pen_mode() == PenMode::absolute;
  const char* hint =
      !mouse_is_pen(state) ? "view: MMB orbit  Shift pan  Ctrl/wheel zoom  numpad 1 3 7  Home  F"
      : absolute           ? "absolute pen: point at the floor, LMB go / draw a path  "
                             "(M: relative, Alt: view)"
                 : "mouse = pen: LMB move  RMB tilt  MMB press  wheel pressure  (M: absolute, "
                   "Alt: view)";
  // Beside the controls if it fits, else under them, where they start.
  ImGui::SameLine();
  if (ImGui::CalcTextSize(hint).x > ImGui::GetContentRegionAvail().x - 8) {
    ImGui::NewLine();
    ImGui::SetCursorPosX(left);
  }
  ImGui::TextDisabled("%s", hint);
}

}  // namespace

void viewport_panel(EditorState& state, Renderer& renderer) {
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  // The 3D image covers the whole content region: a background under it would
  // be filled for nothing (a software rasteriser pays for every pixel).
  begin_panel(state.panel_layout, "Viewport",
              ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse, false);
  ImGui::PopStyleVar();
  const ImVec2 size = ImGui::GetContentRegionAvail();
  const int width = std::max(int(size.x), 16), height = std::max(int(size.y), 16);
  const Figure* live = state.preview.active ? state.preview.preview.figure() : nullptr;
  FigureDrawing figure = live                   ? preview_figure(*live)
                         : state.preview.active ? FigureDrawing{}
                                                : figure_at(state);
  if (state.show_mesh && state.document) figure.mesh = state.document->mesh();
  const ImVec2 corner = ImGui::GetCursorScreenPos();
  // ImGui gives the hover to the first item submitted under the mouse: the
  // toolbar goes before the view's button, or the button would take its
  // clicks. It is drawn over the scene and the gizmos all the same (channel 1).
  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->ChannelsSplit(2);
  draw->ChannelsSetCurrent(1);
  ImGui::SetCursorScreenPos(ImVec2(corner.x + 8, corner.y + 6));
  toolbar(state);
  if (state.preview.active && !live) {
    ImGui::SetCursorScreenPos(ImVec2(corner.x + 8, corner.y + 36));
    const std::string& why = state.preview.preview.error();
    ImGui::PushTextWrapPos(corner.x + width - 16);
    ImGui::TextColored(ImVec4(1, 0.6f, 0.4f, 1), "No figure to preview: %s",
                       why.empty() ? "no set open" : why.c_str());
    ImGui::PopTextWrapPos();
  }
  draw->ChannelsSetCurrent(0);
  ImGui::SetCursorScreenPos(corner);
  ImGui::InvisibleButton("view", ImVec2(float(width), float(height)),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonMiddle |
                             ImGuiButtonFlags_MouseButtonRight);
  name_item(state.widgets, "Viewport/view");
  navigate(state, figure, float(height));
  // The scene is drawn into the window when ImGui renders this window, under
  // the gizmos and the toolbar; GL counts y from the bottom.
  const ImGuiIO& io = ImGui::GetIO();
  const ImVec2 scale = io.DisplayFramebufferScale;
  renderer.queue(state.camera, std::move(figure), int(corner.x * scale.x),
                 int((io.DisplaySize.y - corner.y - float(height)) * scale.y),
                 int(float(width) * scale.x), int(float(height) * scale.y));
  draw->AddCallback(draw_scene, &renderer);
  draw->AddCallback(ImDrawCallback_ResetRenderState, nullptr);
  if (live)
    draw_pen_gizmos(state.preview, state.camera, corner, ImVec2(float(width), float(height)));
  draw->ChannelsMerge();
  end_panel();
}

}  // namespace penmime::editor
