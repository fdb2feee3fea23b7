#include "state_report.h"

#include <imgui_internal.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "pen_input.h"
#include "penmime/pipeline/file_write.h"

namespace penmime::editor {
namespace {

using nlohmann::json;

json vector3(const Eigen::Vector3f& v) {
  return json::array({v.x(), v.y(), v.z()});
}

json camera_report(const Camera& c) {
  return {{"yaw", c.yaw},
          {"pitch", c.pitch},
          {"distance", c.distance},
          {"target", vector3(c.target)},
          {"eye", vector3(c.eye())}};
}

json figure_report(const Figure& figure) {
  json parameters = json::object();
  for (int k = 0; k < kParameterCount; ++k)
    parameters[std::string(parameter_name(Parameter(k)))] = figure.parameters()[k];
  const CharacterFrame frame = figure.character_frame();
  const PenIntent& pen = figure.pen();
  const auto point = [](bool shown, const Eigen::Vector2f& p) {
    return shown ? json{p.x(), p.y()} : json(nullptr);
  };
  return {{"module", std::string(module_name(figure.module()))},
          {"pen",
           {{"mode", pen.mode == PenMode::absolute ? "absolute" : "relative"},
            {"target", point(pen.shows_target, pen.target)},
            {"goal", point(pen.steering, pen.goal)}}},
          {"ground_position", {frame.ground_position.x(), frame.ground_position.y()}},
          {"yaw", frame.yaw},
          {"root", vector3(figure.world_transforms()[0].translation())},
          {"parameters", parameters},
          {"time", figure.time()}};
}

json document_report(EditorState& state) {
  Document& doc = *state.document;
  json examples = json::array();
  for (const ExampleRecord& e : doc.contents().examples)
    examples.push_back({{"name", e.name},
                        {"module", std::string(module_name(e.module))},
                        {"first_frame", e.first_frame},
                        {"last_frame", e.last_frame}});
  json clips = json::array();
  for (const ClipRecord& c : doc.contents().clips)
    clips.push_back({{"name", c.name}, {"frames", c.frame_count}});
  json out = {{"path", doc.path()},         {"dirty", doc.dirty()},
              {"revision", doc.revision()}, {"can_undo", doc.can_undo()},
              {"can_redo", doc.can_redo()}, {"undo", doc.undo_name()},
              {"redo", doc.redo_name()},    {"clips", clips},
              {"examples", examples}};
  if (const ExampleRecord* e = selected_example(state)) {
    json keyframes = json::array(), parameters = json::object();
    for (const ClipKeyframe& k : doc.contents().keyframes.at(e->id))
      keyframes.push_back({{"frame", k.frame}, {"kind", std::string(keyframe_name(k.kind))}});
    for (const ParameterRecord& p : doc.contents().parameters.at(e->id))
      parameters[std::string(parameter_name(p.name))] = {{"value", p.value}, {"manual", p.manual}};
    out["keyframes"] = keyframes;
    out["parameters"] = parameters;
  }
  return out;
}

// The parameter-space plot's axes as the x and y combos show them: one for
// a one-parameter module.
json plot_axes_report(const EditorState& state) {
  const std::vector<Parameter>& parameters = module_parameters(state.plot_module);
  const int* axes = state.plot_axes[int(state.plot_module)];
  json out = json::array();
  for (int a = 0; a < std::min<int>(2, int(parameters.size())); ++a)
    out.push_back(std::string(
        parameter_name(parameters[std::clamp(axes[a], 0, int(parameters.size()) - 1)])));
  return out;
}

// The performance's track, in frames of kPerformanceFps: its length, the
// trim, the replay's playhead and whether it holds or loops.
json performance_report(const PreviewState& p) {
  const FrameRange& trim = p.preview.trim();
  return {{"fps", kPerformanceFps},
          {"frames", p.preview.performance_frames()},
          {"in", trim.first},
          {"out", trim.last},
          {"playhead", replay_frame(p)},
          {"held", p.replay_held},
          {"loop", p.loop}};
}

}  // namespace

bool write_state_report(const std::string& path, EditorState& state, int frame) {
  static constexpr const char* kSources[] = {"mouse", "gamepad", "tablet", "replay"};
  const PreviewState& p = state.preview;
  const ClipRecord* clip = current_clip(state);
  json widgets = json::object();
  for (const auto& [name, r] : state.widgets.current) widgets[name] = {r.x, r.y, r.z, r.w};
  // The module the import form makes examples of.
  const int import_module_index = state.import_form.module;
  const std::string import_module =
      import_module_index == 0
          ? "clips only"
          : std::string(module_name(static_cast<ModuleKind>(import_module_index - 1)));
  json out = {{"frame", frame},
              {"mode", p.active ? "pen preview" : "clips"},
              {"pen_source", kSources[int(p.source)]},
              {"follow", state.follow},
              {"show_mesh", state.show_mesh},
              {"playing", state.playing},
              {"clip", clip ? clip->name : ""},
              {"clip_frames", clip ? clip->frame_count : 0},
              {"example", state.example},
              {"current_frame", state.frame},
              {"status", state.status},
              {"camera", camera_report(state.camera)},
              {"plot_module", std::string(module_name(state.plot_module))},
              {"plot_axes", plot_axes_report(state)},
              {"import_module", import_module},
              {"recording", p.preview.recording()},
              {"beginner", p.preview.beginner()},
              {"performance_samples", p.preview.performance().size()},
              {"performance", performance_report(p)},
              {"widgets", widgets}};
  // Which window has the mouse, for a script whose click went elsewhere.
  const ImGuiContext& g = *ImGui::GetCurrentContext();
  if (g.HoveredWindow) out["hovered_window"] = g.HoveredWindow->Name;
  out["hovered_id"] = g.HoveredIdPreviousFrame;
  out["mouse"] = {g.IO.MousePos.x, g.IO.MousePos.y};
  if (state.document) out["document"] = document_report(state);
  if (p.plot_drive) {
    json values = json::object();
    for (int k = 0; k < kParameterCount; ++k)
      values[std::string(parameter_name(Parameter(k)))] = p.plot_drive->parameters[k];
    out["plot_drive"] = {{"module", std::string(module_name(p.plot_drive->module))},
                         {"parameters", values}};
  }
  if (const Figure* figure = p.active ? p.preview.figure() : nullptr)
    out["figure"] = figure_report(*figure);
  try {
    write_file_atomically(path, out.dump(1) + "\n");
  } catch (const std::exception&) {
    return false;
  }
  return true;
}

}  // namespace penmime::editor
