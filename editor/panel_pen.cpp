// The pen preview panel: where the pen comes from and how it is doing, the
// recording of a performance (record, replay, trim, export the motion and
// the trace), and the motion parameters over the last seconds.

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "history_plot.h"
#include "panels.h"
#include "pen_input.h"
#include "penmime/pen_trace.h"
#include "penmime/pipeline/bvh.h"
#include "penmime/pipeline/file_write.h"
#include "penmime/pipeline/gltf_writer.h"
#include "performance_track.h"

namespace penmime::editor {
namespace {

void source_status(EditorState& state) {
  PreviewState& p = state.preview;
  switch (p.source) {
    case PenSource::mouse:
      ImGui::Text("mouse pen, pressure level %.2f", p.mouse.pressure_level());
      break;
    case PenSource::gamepad:
      if (p.gamepad_name.empty())
        ImGui::TextColored(ImVec4(1, 0.7f, 0.4f, 1), "no gamepad connected");
      else
        ImGui::Text("gamepad: %s", p.gamepad_name.c_str());
      ImGui::TextDisabled("L stick move, R stick tilt, trigger press");
      break;
    case PenSource::tablet:
      if (p.tablet && p.tablet->reading()) {
        ImGui::TextWrapped("tablet: %s", p.tablet->status().c_str());
      } else {
        ImGui::TextColored(ImVec4(1, 0.7f, 0.4f, 1), "no tablet");
        ImGui::TextWrapped("%s", p.tablet ? p.tablet->status().c_str() : "");
        if (ImGui::SmallButton("Look again")) p.tablet = std::make_unique<TabletSource>();
        name_item(state.widgets, "Pen/Look again");
      }
      break;
    case PenSource::replay:
      ImGui::Text("replay %.2f s%s", p.replay_elapsed,
                  p.replay_held ? " (held)"
                  : p.loop      ? " (loop)"
                                : "");
      break;
  }
}

// `path` as the user typed it, with a refusal in the status line when empty.
bool export_path(EditorState& state, const char* path, const char* what) {
  if (path[0]) return true;
  state.status = std::string(what) + ": give a file name";
  return false;
}

void export_motion(EditorState& state) {
  PreviewState& p = state.preview;
  if (!export_path(state, p.motion_path, "export motion")) return;
  const std::string path = p.motion_path;
  const std::string ext = std::filesystem::path(path).extension().string();
  try {
    if (ext != ".bvh" && ext != ".glb")
      throw std::runtime_error("expected a .bvh or .glb file name");
    const Clip motion = performance_motion(*p.preview.motion_set(), p.preview.performance(),
                                           p.preview.trim(), p.preview.performance_mode());
    if (ext == ".bvh")
      write_bvh(motion, path);  // to a temporary name, then renamed
    else
      write_glb(motion, path);
    state.status = "wrote " + path + " (" + trim_seconds(p.preview.trim()) + ": " +
                   std::to_string(motion.frame_count) + " frames at 60 fps)";
  } catch (const std::exception& e) {
    state.status = "export motion: " + path + ": " + e.what();
  }
}

void export_trace(EditorState& state) {
  PreviewState& p = state.preview;
  if (!export_path(state, p.trace_path, "save trace")) return;
  try {
    const std::vector<PenSample> trace = trim_trace(p.preview.performance(), p.preview.trim());
    write_file_atomically(p.trace_path, format_pen_trace(trace));
    state.status = "wrote " + std::string(p.trace_path) + " (" + trim_seconds(p.preview.trim()) +
                   ": " + std::to_string(trace.size()) + " samples)";
  } catch (const std::exception& e) {
    state.status = std::string("save trace: ") + e.what();
  }
}

void load_trace(EditorState& state) {
  PreviewState& p = state.preview;
  const PenTraceResult trace = read_pen_trace(p.trace_path);
  if (!trace) {
    state.status = trace.error;
    return;
  }
  p.preview.set_performance(trace.samples);
  replay_from(state, 0);
  state.status = "replaying " + std::string(p.trace_path);
}

// The "Beginner" preset: the intent filter for new users.
void beginner_box(EditorState& state) {
  PenPreview& preview = state.preview.preview;
  bool beginner = preview.beginner();
  if (ImGui::Checkbox("Beginner", &beginner)) preview.set_beginner(beginner);
  name_item(state.widgets, "Pen/Beginner");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "The intent filter: small tilts and light pressure are ignored,\n"
        "and only a firm press jumps.");
}

void recording(EditorState& state) {
  PreviewState& p = state.preview;
  PenPreview& preview = p.preview;
  if (preview.recording()) {
    if (ImGui::Button("Stop")) preview.stop_recording();
    name_item(state.widgets, "Pen/Stop");
    ImGui::SameLine();
    ImGui::TextColored(ImVec4(1, 0.35f, 0.3f, 1), "recording %zu samples",
                       preview.performance().size());
    return;
  }
  if (ImGui::Button("Record")) {
    if (p.source == PenSource::replay) choose_source(state, PenSource::mouse);
    preview.start_recording();
  }
  name_item(state.widgets, "Pen/Record");
  ImGui::SameLine();
  const bool have = !preview.performance().empty();
  ImGui::BeginDisabled(!have);
  if (ImGui::Button("Replay")) replay_from(state, preview.trim().first);
  name_item(state.widgets, "Pen/Replay");
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("Restart")) preview.restart();
  name_item(state.widgets, "Pen/Restart");
  ImGui::SameLine();
  // Replay goes round the trim rather than stopping at its end.
  ImGui::Checkbox("Loop", &p.loop);
  name_item(state.widgets, "Pen/Loop");
  if (have) performance_track(state);
  ImGui::SetNextItemWidth(-90);
  ImGui::InputText("##motion", p.motion_path, sizeof p.motion_path);
  name_item(state.widgets, "Pen/motion path");
  ImGui::SameLine();
  ImGui::BeginDisabled(!have);
  if (ImGui::Button("Export", ImVec2(-1, 0))) export_motion(state);
  name_item(state.widgets, "Pen/Export");
  ImGui::EndDisabled();
  ImGui::SetNextItemWidth(-90);
  ImGui::InputText("##trace", p.trace_path, sizeof p.trace_path);
  name_item(state.widgets, "Pen/trace path");
  ImGui::SameLine();
  ImGui::BeginDisabled(!have);
  if (ImGui::Button("Save", ImVec2(40, 0))) export_trace(state);
  name_item(state.widgets, "Pen/Save");
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("Load", ImVec2(-1, 0))) load_trace(state);
  name_item(state.widgets, "Pen/Load");
}

void parameter_plots(const PenPreview& preview) {
  const std::vector<History>& history = preview.parameter_history();
  const float row = std::max(
      (ImGui::GetContentRegionAvail().y - ImGui::GetStyle().ItemSpacing.y * kParameterCount) /
          kParameterCount,
      14.0f);
  for (int k = 0; k < kParameterCount && k < int(history.size()); ++k) {
    const History& h = history[k];
    const float latest = h.values[(h.next + History::kLength - 1) % History::kLength];
    char label[64];
    std::snprintf(label, sizeof label, "%s %.2f", std::string(parameter_name(Parameter(k))).c_str(),
                  latest);
    const auto [lo, hi] = std::minmax_element(h.values.begin(), h.values.end());
    // A flat line still gets a span, so that noise does not fill the plot.
    const float span = std::max(*hi - *lo, k == int(Parameter::speed) ? 0.5f : 1.0f);
    const float mid = (*hi + *lo) / 2;
    // Drawn as PlotLines draws, but as one polyline with flat runs merged.
    ImGui::PushID(k);
    const ImVec2 origin = ImGui::GetCursorScreenPos(), size(ImGui::GetContentRegionAvail().x, row);
    ImGui::InvisibleButton("##p", size);
    const ImGuiStyle& style = ImGui::GetStyle();
    ImDrawList* draw = ImGui::GetWindowDrawList();
    draw->AddRectFilled(origin, ImVec2(origin.x + size.x, origin.y + size.y),
                        ImGui::GetColorU32(ImGuiCol_FrameBg), style.FrameRounding);
    const ImVec2 pad = style.FramePadding;
    add_history_line(draw, h, ImVec2(origin.x + pad.x, origin.y + pad.y),
                     ImVec2(size.x - 2 * pad.x, size.y - 2 * pad.y), mid - span / 2 - 0.01f,
                     mid + span / 2 + 0.01f, ImGui::GetColorU32(ImGuiCol_PlotLines), 1.0f);
    const float text = ImGui::CalcTextSize(label).x;
    draw->AddText(ImVec2(origin.x + (size.x - text) / 2, origin.y + pad.y),
                  ImGui::GetColorU32(ImGuiCol_Text), label);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("%.3f", history_value_at(h, origin.x + pad.x, size.x - 2 * pad.x,
                                                 ImGui::GetIO().MousePos.x));
    ImGui::PopID();
  }
}

}  // namespace

void pen_panel(EditorState& state) {
  begin_panel(state.panel_layout, "Pen preview");
  PreviewState& p = state.preview;
  if (!p.preview.figure()) {
    ImGui::TextDisabled("%s",
                        p.preview.error().empty() ? "No set open." : p.preview.error().c_str());
    end_panel();
    return;
  }
  // Controls on the left, the plots beside them.
  const ImVec2 room = ImGui::GetContentRegionAvail();
  const float controls = std::clamp(room.x * 0.48f, 200.0f, 320.0f);
  ImGui::BeginChild("controls", ImVec2(controls, 0));
  source_status(state);
  beginner_box(state);
  ImGui::Separator();
  recording(state);
  ImGui::EndChild();
  ImGui::SameLine();
  ImGui::BeginChild("plots", ImVec2(0, 0));
  ImGui::TextDisabled("motion parameters, last %d s", int(History::kLength / History::kRate));
  parameter_plots(p.preview);
  ImGui::EndChild();
  end_panel();
}

}  // namespace penmime::editor
