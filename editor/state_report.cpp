#include "state_report.h"

#include <imgui_internal.h>

#include <nlohmann/json.hpp>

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
  return {{"module", std::string(module_name(figure.module()))},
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
  json out = {{"path", doc.path()},         {"dirty", doc.dirty()},
              {"revision", doc.revision()}, {"can_undo", doc.can_undo()},
              {"can_redo", doc.can_redo()}, {"undo", doc.undo_name()},
              {"redo", doc.redo_name()},    {"examples", examples}};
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

}  // namespace

bool write_state_report(const std::string& path, EditorState& state, int frame) {
  static constexpr const char* kSources[] = {"mouse", "gamepad", "tablet", "replay"};
  const PreviewState& p = state.preview;
  const ClipRecord* clip = current_clip(state);
  json widgets = json::object();
  for (const auto& [name, r] : state.widgets.current) widgets[name] = {r.x, r.y, r.z, r.w};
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
              {"recording", p.preview.recording()},
              {"performance_samples", p.preview.performance().size()},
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
