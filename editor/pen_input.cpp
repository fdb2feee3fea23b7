#include "pen_input.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace penmime::editor {
namespace {

// A playhead summed from steps of 1/60 s lands a rounding error off a frame:
// within this, it is on it.
constexpr double kFrameSlack = 1e-6;

// The first connected gamepad (GLFW's mapping database knows its axes), or -1.
int first_gamepad() {
  for (int id = GLFW_JOYSTICK_1; id <= GLFW_JOYSTICK_LAST; ++id)
    if (glfwJoystickIsGamepad(id)) return id;
  return -1;
}

void read_gamepad(PreviewState& p, double dt, double now) {
  const int id = first_gamepad();
  GLFWgamepadstate pad;
  if (id < 0 || !glfwGetGamepadState(id, &pad)) {
    // No samples: the pen interface lets the figure come to rest.
    p.gamepad_name.clear();
    return;
  }
  const char* name = glfwGetGamepadName(id);
  p.gamepad_name = name && *name ? name : "gamepad " + std::to_string(id + 1);
  GamepadInput in;
  in.left_x = pad.axes[GLFW_GAMEPAD_AXIS_LEFT_X];
  in.left_y = pad.axes[GLFW_GAMEPAD_AXIS_LEFT_Y];
  in.right_x = pad.axes[GLFW_GAMEPAD_AXIS_RIGHT_X];
  in.right_y = pad.axes[GLFW_GAMEPAD_AXIS_RIGHT_Y];
  in.left_trigger = pad.axes[GLFW_GAMEPAD_AXIS_LEFT_TRIGGER];
  in.right_trigger = pad.axes[GLFW_GAMEPAD_AXIS_RIGHT_TRIGGER];
  p.fresh.push_back(p.gamepad.update(now, dt, in));
}

// How tall the figure stands now (its joints' height span), 1.8 m without one.
float figure_height(const Figure* figure) {
  if (!figure) return 1.8f;
  float lo = 0, hi = 0;
  for (const Eigen::Affine3f& w : figure->world_transforms())
    lo = std::min(lo, w.translation().y()), hi = std::max(hi, w.translation().y());
  return std::clamp(hi - lo, 0.3f, 20.0f);
}

// The playhead moves on by `dt` and the figure is stepped to its frame; past
// the trim it wraps (loop) or stops there.
void advance_replay(PreviewState& p, double dt) {
  const FrameRange trim = p.preview.trim();
  if (!p.replay_held) p.replay_elapsed += dt;
  if (replay_frame(p) > trim.last + kFrameSlack) {
    if (p.loop) {
      p.replay_elapsed -= (trim.last - trim.first + 1) / kPerformanceFps;
    } else {
      p.replay_elapsed = trim.last / kPerformanceFps;
      p.replay_held = true;
    }
  }
  const std::span<const PenSample> fed =
      p.preview.seek(int(std::floor(replay_frame(p) + kFrameSlack)));
  if (!fed.empty()) p.pen = fed.back();
}

}  // namespace

void set_preview(EditorState& state, bool active) {
  PreviewState& p = state.preview;
  p.active = active;
  state.playing = false;
  if (!active) {
    state.frame_figure = true;
    return;
  }
  // Looking along +Z from behind: screen right is the tablet's +x (DESIGN §2).
  state.camera.yaw = float(M_PI);
  state.camera.pitch = 0.45f;  // high enough to see the arrows on the ground
  // Framed by the character's height: a robot and a Bandai actor look alike.
  const float height = figure_height(p.preview.figure());
  state.camera.distance = 2.9f * height;
  state.camera.target = Eigen::Vector3f(0, 0.5f * height, 0);
  state.follow = true;
  state.frame_figure = false;  // wide enough to see where the figure goes
}

void choose_source(EditorState& state, PenSource source) {
  PreviewState& p = state.preview;
  p.source = source;
  if (source == PenSource::tablet && !p.tablet) p.tablet = std::make_unique<TabletSource>();
  if (source != PenSource::tablet) p.tablet.reset();  // frees the device for other programs
  if (source == PenSource::replay) replay_from(state, p.preview.trim().first);
}

void replay_from(EditorState& state, int frame) {
  PreviewState& p = state.preview;
  p.source = PenSource::replay;
  p.tablet.reset();
  p.replay_elapsed = frame / kPerformanceFps;
  p.replay_held = false;
  p.preview.seek(frame);
}

void scrub_to(EditorState& state, int frame) {
  replay_from(state, frame);
  state.preview.replay_held = true;
}

double replay_frame(const PreviewState& p) {
  return p.replay_elapsed * kPerformanceFps;
}

void advance_preview(EditorState& state, double dt, double now) {
  PreviewState& p = state.preview;
  if (!state.document || !p.preview.sync(*state.document)) return;
  p.fresh.clear();
  if (p.plot_drive) {
    p.preview.drive(dt, p.plot_drive->module, p.plot_drive->parameters);
    return;
  }
  switch (p.source) {
    case PenSource::mouse:
      p.fresh.push_back(p.mouse.update(now, p.mouse_input));
      break;
    case PenSource::gamepad:
      read_gamepad(p, dt, now);
      break;
    case PenSource::tablet:
      if (p.tablet) p.tablet->drain(p.fresh);
      break;
    case PenSource::replay:
      advance_replay(p, dt);
      break;
  }
  p.mouse_input = MouseInput{p.mouse_input.left, p.mouse_input.middle, p.mouse_input.right};
  if (p.source == PenSource::replay) return;  // it stepped the figure frame by frame
  if (!p.fresh.empty()) p.pen = p.fresh.back();
  p.preview.update(dt, p.fresh);
}

}  // namespace penmime::editor
