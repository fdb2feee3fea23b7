// Modules & examples: the examples of each module with their leave-one-out
// error, the selected example's module, range and parameter table, new
// examples from the current clip, and validation messages that jump to their frame.

#include <algorithm>
#include <cmath>

#include "panels.h"

namespace penmime::editor {
namespace {

std::string module_names() {
  std::string out;
  for (int k = 0; k < kModuleKindCount; ++k)
    out += std::string(module_name(static_cast<ModuleKind>(k))) + '\0';
  return out;
}

// NaN when the module has too few examples for leave-one-out.
double leave_one_out_error(const Validation& v, const std::string& example) {
  for (const ModuleCheck& m : v.modules)
    for (const auto& [name, error] : m.leave_one_out)
      if (name == example) return error;
  return std::nan("");
}

void examples_table(EditorState& state, const Validation& validation) {
  const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY |
                                ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_Resizable;
  if (!ImGui::BeginTable("examples", 4, flags, ImVec2(0, 150))) return;
  ImGui::TableSetupScrollFreeze(0, 1);
  ImGui::TableSetupColumn("example", ImGuiTableColumnFlags_WidthStretch, 2);
  ImGui::TableSetupColumn("module", ImGuiTableColumnFlags_WidthStretch, 1.4f);
  ImGui::TableSetupColumn("frames", ImGuiTableColumnFlags_WidthFixed, 64);
  ImGui::TableSetupColumn("LOO m", ImGuiTableColumnFlags_WidthFixed, 44);
  ImGui::TableHeadersRow();
  for (const ExampleRecord& e : state.document->contents().examples) {
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    if (ImGui::Selectable(e.name.c_str(), e.name == state.example,
                          ImGuiSelectableFlags_SpanAllColumns))
      select_example(state, e);
    name_item(state.widgets, "Examples/example " + e.name);
    if (ImGui::IsItemHovered())  // the column may cut the name
      ImGui::SetTooltip("%s: %s, frames %d:%d", e.name.c_str(),
                        std::string(module_name(e.module)).c_str(), e.first_frame, e.last_frame);
    ImGui::TableNextColumn();
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(module_color(e.module)), "%s",
                       std::string(module_name(e.module)).c_str());
    ImGui::TableNextColumn();
    ImGui::Text("%d:%d", e.first_frame, e.last_frame);
    ImGui::TableNextColumn();
    const double error = leave_one_out_error(validation, e.name);
    if (std::isnan(error))
      ImGui::TextDisabled("-");
    else
      ImGui::Text("%.3f", error);
  }
  ImGui::EndTable();
}

void parameter_table(EditorState& state, const ExampleRecord& e) {
  const std::vector<ParameterRecord>& parameters = state.document->contents().parameters.at(e.id);
  if (!ImGui::BeginTable("parameters", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV))
    return;
  ImGui::TableSetupColumn("parameter", ImGuiTableColumnFlags_WidthFixed, 90);
  ImGui::TableSetupColumn("value", ImGuiTableColumnFlags_WidthStretch);
  ImGui::TableSetupColumn("source", ImGuiTableColumnFlags_WidthFixed, 80);
  ImGui::TableHeadersRow();
  for (Parameter p : module_parameters(e.module)) {
    const auto found = std::find_if(parameters.begin(), parameters.end(),
                                    [&](const ParameterRecord& r) { return r.name == p; });
    ImGui::TableNextRow();
    ImGui::PushID(static_cast<int>(p));
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(std::string(parameter_name(p)).c_str());
    ImGui::TableNextColumn();
    double value = found != parameters.end() ? found->value : 0;
    ImGui::SetNextItemWidth(-1);
    // Typing a value (Enter) makes it manual: it wins over the computed one.
    if (ImGui::InputDouble("##value", &value, 0, 0, "%.4f", ImGuiInputTextFlags_EnterReturnsTrue))
      request_edit(state, set_parameter(e.name, p, value));
    name_item(state.widgets, "Examples/parameter " + std::string(parameter_name(p)));
    ImGui::TableNextColumn();
    if (found == parameters.end()) {
      ImGui::TextDisabled("missing");
    } else if (found->manual) {
      if (ImGui::SmallButton("manual x")) request_edit(state, clear_parameter(e.name, p));
      name_item(state.widgets, "Examples/manual " + std::string(parameter_name(p)));
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("forget the typed value, compute it again");
    } else {
      ImGui::TextDisabled("computed");
    }
    ImGui::PopID();
  }
  ImGui::EndTable();
}

void example_details(EditorState& state, const ExampleRecord& e) {
  ImGui::Text("%s", e.name.c_str());
  int module = static_cast<int>(e.module);
  ImGui::SetNextItemWidth(150);
  const std::string modules = module_names();
  if (combo(state.widgets, "Examples/module", "module", &module, modules.c_str()))
    request_edit(state, set_module(e.name, static_cast<ModuleKind>(module)));
  int range[2] = {e.first_frame, e.last_frame};
  ImGui::SetNextItemWidth(150);
  if (ImGui::InputInt2("range", range, ImGuiInputTextFlags_EnterReturnsTrue))
    request_edit(state, set_range(e.name, range[0], range[1]));
  name_item(state.widgets, "Examples/range");
  // On a line of their own when the panel is narrow.
  ImGui::SameLine();
  if (ImGui::GetContentRegionAvail().x < 2 * ImGui::CalcTextSize("first = here").x + 40)
    ImGui::NewLine();
  if (ImGui::SmallButton("first = here"))
    request_edit(state, set_range(e.name, int(std::round(state.frame)), e.last_frame));
  name_item(state.widgets, "Examples/first = here");
  ImGui::SameLine();
  if (ImGui::SmallButton("last = here"))
    request_edit(state, set_range(e.name, e.first_frame, int(std::round(state.frame))));
  name_item(state.widgets, "Examples/last = here");
  parameter_table(state, e);
  if (ImGui::Button("Delete example")) {
    request_edit(state, delete_example(e.name));
    state.example.clear();
  }
  name_item(state.widgets, "Examples/Delete example");
}

void new_example_form(EditorState& state) {
  const ClipRecord* clip = current_clip(state);
  if (!clip) return;
  NewExampleForm& form = state.new_example;
  // The name and the module share what the buttons of the line (this
  // form's and Analyze) leave: at fixed widths the line ran past the left
  // column's 380 px and its last button could not be clicked.
  const ImGuiStyle& style = ImGui::GetStyle();
  const auto button = [&](const char* label) {
    return ImGui::CalcTextSize(label).x + 2 * style.FramePadding.x + style.ItemSpacing.x;
  };
  const float field = std::clamp(
      (ImGui::GetContentRegionAvail().x - button("Add from here") - button("Analyze")) / 2 -
          style.ItemSpacing.x,
      60.0f, 120.0f);
  ImGui::SetNextItemWidth(field);
  ImGui::InputTextWithHint("##name", "new example", form.name, sizeof form.name);
  name_item(state.widgets, "Examples/new name");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(field);
  const std::string modules = module_names();
  combo(state.widgets, "Examples/new module", "##newmodule", &form.module, modules.c_str());
  ImGui::SameLine();
  // The new example runs from the current frame to the clip's end; the range is edited afterwards.
  if (ImGui::Button("Add from here")) {
    const int first = static_cast<int>(std::round(state.frame));
    request_edit(state, add_example(clip->id, static_cast<ModuleKind>(form.module), first,
                                    clip->frame_count - 1, form.name));
    state.example = form.name;  // selected once added; nothing is, if the set refuses it
  }
  name_item(state.widgets, "Examples/Add from here");
}

}  // namespace

void validation_messages(EditorState& state, const Validation& validation) {
  if (validation.ok()) {
    ImGui::TextColored(ImVec4(0.5f, 0.9f, 0.5f, 1), "The set validates.");
    return;
  }
  ImGui::TextColored(ImVec4(1, 0.6f, 0.3f, 1), "%zu problem(s):", validation.problems.size());
  for (size_t k = 0; k < validation.problems.size(); ++k) {
    const SetProblem& p = validation.problems[k];
    const std::string line = (p.example.empty() ? "" : p.example + ": ") + p.message;
    ImGui::PushID(static_cast<int>(k));
    // A click goes to the example and the frame where the problem shows.
    // Wrapped as text, so that a long message is read whole.
    const float wrap = ImGui::GetContentRegionAvail().x;
    const float height = ImGui::CalcTextSize(line.c_str(), nullptr, false, wrap).y;
    const ImVec2 at = ImGui::GetCursorScreenPos();
    if (ImGui::Selectable("##problem", false, 0, ImVec2(wrap, height)) && !p.example.empty())
      if (const ExampleRecord* e = find_example(state, p.example)) {
        select_example(state, *e);
        if (p.frame >= 0) state.frame = p.frame;
      }
    name_item(state.widgets, "Problems/" + std::to_string(k));
    ImGui::GetWindowDrawList()->AddText(nullptr, 0, at, ImGui::GetColorU32(ImGuiCol_Text),
                                        line.c_str(), nullptr, wrap);
    ImGui::PopID();
  }
}

void examples_panel(EditorState& state) {
  begin_panel(state.panel_layout, "Modules & examples");
  if (!state.document) {
    ImGui::TextDisabled("No set open.");
    end_panel();
    return;
  }
  const Validation& validation = state.document->validation();
  examples_table(state, validation);
  new_example_form(state);
  ImGui::SameLine();
  if (ImGui::Button("Analyze")) request_edit(state, analyze());
  name_item(state.widgets, "Examples/Analyze");
  ImGui::Separator();
  if (const ExampleRecord* e = selected_example(state))
    example_details(state, *e);
  else
    ImGui::TextDisabled("Select an example.");
  ImGui::Separator();
  validation_messages(state, validation);
  end_panel();
}

}  // namespace penmime::editor
