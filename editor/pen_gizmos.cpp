#include "pen_gizmos.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

namespace penmime::editor {
namespace {

const ImU32 kTiltColor = IM_COL32(255, 210, 60, 255);
const ImU32 kVelocityColor = IM_COL32(70, 200, 255, 255);
const ImU32 kFacingColor = IM_COL32(255, 90, 160, 255);
constexpr float kTiltBeside = 0.5f;  // m from the figure's ground point to the tilt stick
const ImU32 kTargetColor = IM_COL32(255, 220, 80, 255);
const ImU32 kText = IM_COL32(225, 225, 225, 255);
const ImU32 kPanelBack = IM_COL32(20, 21, 24, 200);

// World to screen through the camera; nothing for points behind it.
struct Projection {
  Eigen::Matrix4f view_projection;
  ImVec2 corner, size;

  std::optional<ImVec2> operator()(const Eigen::Vector3f& p) const {
    const Eigen::Vector4f c = view_projection * p.homogeneous();
    if (c.w() < 1e-4f) return std::nullopt;
    return ImVec2(corner.x + (c.x() / c.w() + 1) / 2 * size.x,
                  corner.y + (1 - c.y() / c.w()) / 2 * size.y);
  }
};

void line(ImDrawList* draw, const Projection& project, const Eigen::Vector3f& a,
          const Eigen::Vector3f& b, ImU32 color, float thickness) {
  const auto pa = project(a), pb = project(b);
  if (pa && pb) draw->AddLine(*pa, *pb, color, thickness);
}

// An arrow on the ground from `from` along `direction` (x, z), `length` metres.
void ground_arrow(ImDrawList* draw, const Projection& project, const Eigen::Vector3f& from,
                  const Eigen::Vector2f& direction, float length, ImU32 color) {
  if (length < 1e-3f) return;
  const Eigen::Vector3f d(direction.x(), 0, direction.y()), side(-direction.y(), 0, direction.x());
  const Eigen::Vector3f tip = from + d * length;
  const float head = std::min(0.12f, length * 0.4f);
  line(draw, project, from, tip, color, 3);
  line(draw, project, tip, tip - d * head + side * head * 0.6f, color, 3);
  line(draw, project, tip, tip - d * head - side * head * 0.6f, color, 3);
}

// A vertical bar with its label below; `value` 0..1 of the bar's height.
void bar(ImDrawList* draw, ImVec2 at, float height, float value, ImU32 color, const char* label,
         float mark = -1) {
  const float width = 18;
  draw->AddRectFilled(at, ImVec2(at.x + width, at.y + height), IM_COL32(50, 52, 58, 255));
  const float v = std::clamp(value, 0.0f, 1.0f);
  draw->AddRectFilled(ImVec2(at.x, at.y + height * (1 - v)), ImVec2(at.x + width, at.y + height),
                      color);
  if (mark >= 0) {
    const float y = at.y + height * (1 - std::clamp(mark, 0.0f, 1.0f));
    draw->AddLine(ImVec2(at.x - 3, y), ImVec2(at.x + width + 3, y), IM_COL32_WHITE, 1);
  }
  draw->AddText(ImVec2(at.x - 4, at.y + height + 3), kText, label);
}

// A circle on the floor around `centre` (world x, z).
void ground_ring(ImDrawList* draw, const Projection& project, const Eigen::Vector2f& centre,
                 float radius, ImU32 color) {
  constexpr int kSegments = 24;
  for (int k = 0; k < kSegments; ++k) {
    const auto at = [&](int i) {
      const float a = float(2 * M_PI * i / kSegments);
      return Eigen::Vector3f(centre.x() + radius * std::cos(a), 0.01f,
                             centre.y() + radius * std::sin(a));
    };
    line(draw, project, at(k), at(k + 1), color, 2);
  }
}

void pressure_bars(ImDrawList* draw, const PenIntent& pen, const InterfaceConfig& config,
                   ImVec2 corner, ImVec2 size) {
  const float height = 90;
  const ImVec2 box(corner.x + 10, corner.y + size.y - height - 46);
  draw->AddRectFilled(box, ImVec2(box.x + 150, box.y + height + 36), kPanelBack, 4);
  draw->AddText(ImVec2(box.x + 8, box.y + 4), kText, "pressure");
  const ImVec2 at(box.x + 14, box.y + 22);
  bar(draw, at, height - 10, pen.pressure, IM_COL32(200, 200, 200, 255), "raw");
  bar(draw, ImVec2(at.x + 46, at.y), height - 10, pen.pressure_slow, IM_COL32(120, 170, 255, 255),
      "duck");
  // The high-pass scaled so that the jump threshold sits at a fifth of the bar.
  const float scale = 0.2f / std::max(config.jump_threshold, 1e-3f);
  bar(draw, ImVec2(at.x + 92, at.y), height - 10, (pen.pressure_fast - pen.pressure_slow) * scale,
      IM_COL32(120, 230, 120, 255), "jump", 0.2f);
}

void module_text(ImDrawList* draw, const Figure& figure, const PenIntent& pen, ImVec2 corner,
                 ImVec2 size) {
  char text[160];
  std::snprintf(text, sizeof text, "%s   phase %.2f\npen %.0f mm/s   speed %.2f m/s%s",
                std::string(module_name(figure.module())).c_str(), figure.phase(), pen.pen_speed,
                figure.parameters()[int(Parameter::speed)],
                pen.in_range ? "" : "\npen out of range");
  const ImVec2 extent = ImGui::CalcTextSize(text);
  // Below the toolbar's two lines (controls and the mouse hint), right-aligned.
  const ImVec2 at(corner.x + size.x - extent.x - 18, corner.y + 58);
  draw->AddRectFilled(ImVec2(at.x - 8, at.y - 6), ImVec2(at.x + extent.x + 8, at.y + extent.y + 6),
                      kPanelBack, 4);
  draw->AddText(at, kText, text);
}

void legend(ImDrawList* draw, ImVec2 corner, ImVec2 size) {
  const char* names[] = {"pen tilt", "pen velocity", "facing"};
  const ImU32 colors[] = {kTiltColor, kVelocityColor, kFacingColor};
  float x = corner.x + 170;
  const float y = corner.y + size.y - 24;
  for (int k = 0; k < 3; ++k) {
    draw->AddLine(ImVec2(x, y + 7), ImVec2(x + 18, y + 7), colors[k], 3);
    draw->AddText(ImVec2(x + 24, y), kText, names[k]);
    x += 34 + ImGui::CalcTextSize(names[k]).x;
  }
}

}  // namespace

void draw_pen_gizmos(const PreviewState& preview, const Camera& camera, ImVec2 corner,
                     ImVec2 size) {
  const Figure* figure = preview.preview.figure();
  if (!figure) return;
  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->PushClipRect(corner, ImVec2(corner.x + size.x, corner.y + size.y), true);
  const Projection project{camera.projection(size.x / std::max(size.y, 1.0f)) * camera.view(),
                           corner, size};
  const CharacterFrame frame = figure->character_frame();
  const Eigen::Vector3f ground(frame.ground_position.x(), 0.01f, frame.ground_position.y());
  const PenIntent& pen = figure->pen();

  ground_arrow(draw, project, ground, {std::sin(frame.yaw), std::cos(frame.yaw)}, 0.6f,
               kFacingColor);
  // Half a second of the speed the pen asks for, at least a stub while it moves.
  const float requested = figure->motion_set().config.speed_gain * pen.pen_speed;
  if (pen.in_range && pen.pen_speed > 1)
    ground_arrow(draw, project, ground, pen.pen_direction_world, std::max(requested * 0.5f, 0.1f),
                 kVelocityColor);
  if (preview.pen.in_range) {
    // The pen's top leans to tablet +x (world -X) and toward the user (world -Z).
    // Beside the figure as the camera sees it, so that it hides no limb.
    const float tx = float(preview.pen.tilt_x * M_PI / 180),
                ty = float(preview.pen.tilt_y * M_PI / 180);
    const Eigen::Vector3f up = Eigen::Vector3f(-std::sin(tx), 1, -std::sin(ty)).normalized() * 0.7f;
    Eigen::Vector3f screen_right = camera.view().block<1, 3>(0, 0).transpose();
    screen_right.y() = 0;
    const Eigen::Vector3f foot = ground + kTiltBeside * screen_right.normalized();
    line(draw, project, foot, foot + up, kTiltColor, 4);
    if (const auto top = project(foot + up)) draw->AddCircleFilled(*top, 5, kTiltColor);
  }
  // Absolute mode: the floor point under the pen, and the goal the figure walks to.
  if (pen.mode == PenMode::absolute && pen.shows_target)
    ground_ring(draw, project, pen.target, 0.12f, kTargetColor);
  if (pen.mode == PenMode::absolute && pen.steering)
    ground_ring(draw, project, pen.goal, 0.25f, kFacingColor);
  pressure_bars(draw, pen, figure->motion_set().config, corner, size);
  module_text(draw, *figure, pen, corner, size);
  legend(draw, corner, size);
  draw->PopClipRect();
}

}  // namespace penmime::editor
