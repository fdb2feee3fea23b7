// Parameter space: the examples of one module as points on two of its
// parameter axes, so gaps and duplicates in the coverage show at a glance.

#include <algorithm>
#include <cmath>

#include "panels.h"

namespace penmime::editor {
namespace {

struct PlotPoint {
  const ExampleRecord* example;
  double x, y;
};

double parameter_value(const std::vector<ParameterRecord>& parameters, Parameter p) {
  for (const ParameterRecord& r : parameters)
    if (r.name == p) return r.value;
  return 0;
}

void axis_choices(EditorState& state, const std::vector<Parameter>& axes) {
  std::string names;
  for (Parameter p : axes) names += std::string(parameter_name(p)) + '\0';
  for (int a = 0; a < 2; ++a) {
    state.plot_axes[a] = std::clamp(state.plot_axes[a], 0, int(axes.size()) - 1);
    if (a) ImGui::SameLine();
    ImGui::SetNextItemWidth(110);
    ImGui::Combo(a ? "y" : "x", &state.plot_axes[a], names.c_str());
  }
}

void draw_plot(EditorState& state, const std::vector<PlotPoint>& points, const char* x_name,
               const char* y_name) {
  const ImVec2 size(ImGui::GetContentRegionAvail().x,
                    std::max(ImGui::GetContentRegionAvail().y, 80.0f));
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->AddRectFilled(origin, ImVec2(origin.x + size.x, origin.y + size.y),
                      IM_COL32(30, 31, 35, 255));
  ImGui::InvisibleButton("plot", size);
  const bool clicked = ImGui::IsItemClicked();
  double lo[2] = {0, 0}, hi[2] = {0, 0};
  for (const PlotPoint& p : points) {
    lo[0] = std::min(lo[0], p.x), hi[0] = std::max(hi[0], p.x);
    lo[1] = std::min(lo[1], p.y), hi[1] = std::max(hi[1], p.y);
  }
  // A margin so that no point sits on the frame; a flat axis still gets a span.
  for (int a = 0; a < 2; ++a) {
    const double margin = std::max((hi[a] - lo[a]) * 0.12, 1e-3);
    lo[a] -= margin, hi[a] += margin;
  }
  const float pad = 24;
  auto screen = [&](double x, double y) {
    return ImVec2(
        origin.x + pad + float((x - lo[0]) / (hi[0] - lo[0])) * (size.x - 2 * pad),
        origin.y + size.y - pad - float((y - lo[1]) / (hi[1] - lo[1])) * (size.y - 2 * pad));
  };
  const ImVec2 zero = screen(0, 0);
  const ImU32 axis_color = IM_COL32(90, 90, 95, 255);
  draw->AddLine(ImVec2(origin.x + pad, zero.y), ImVec2(origin.x + size.x - pad, zero.y),
                axis_color);
  draw->AddLine(ImVec2(zero.x, origin.y + pad), ImVec2(zero.x, origin.y + size.y - pad),
                axis_color);
  char text[64];
  std::snprintf(text, sizeof text, "%s %.2f..%.2f", x_name, lo[0], hi[0]);
  draw->AddText(ImVec2(origin.x + pad, origin.y + size.y - pad + 4), IM_COL32(170, 170, 170, 255),
                text);
  std::snprintf(text, sizeof text, "%s %.2f..%.2f", y_name, lo[1], hi[1]);
  draw->AddText(ImVec2(origin.x + 4, origin.y + 4), IM_COL32(170, 170, 170, 255), text);
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  for (const PlotPoint& p : points) {
    const ImVec2 s = screen(p.x, p.y);
    const bool selected = p.example->name == state.example;
    draw->AddCircleFilled(s, selected ? 7.0f : 5.0f, module_color(p.example->module));
    if (selected) draw->AddCircle(s, 9, IM_COL32_WHITE, 0, 2);
    draw->AddText(ImVec2(s.x + 8, s.y - 7), IM_COL32(210, 210, 210, 255), p.example->name.c_str());
    const float dx = mouse.x - s.x, dy = mouse.y - s.y;
    if (dx * dx + dy * dy < 64) {
      ImGui::SetTooltip("%s\n%s %.3f\n%s %.3f", p.example->name.c_str(), x_name, p.x, y_name, p.y);
      if (clicked) select_example(state, *p.example);
    }
  }
}

}  // namespace

void parameter_space_panel(EditorState& state) {
  ImGui::Begin("Parameter space");
  if (!state.document || state.document->contents().examples.empty()) {
    ImGui::TextDisabled("No examples.");
    ImGui::End();
    return;
  }
  const SetContents& contents = state.document->contents();
  // Follow the selected example's module; otherwise keep the chosen one.
  if (const ExampleRecord* e = selected_example(state)) state.plot_module = e->module;
  std::vector<ModuleKind> modules;
  for (const ExampleRecord& e : contents.examples)
    if (std::find(modules.begin(), modules.end(), e.module) == modules.end())
      modules.push_back(e.module);
  if (std::find(modules.begin(), modules.end(), state.plot_module) == modules.end())
    state.plot_module = modules.front();
  ImGui::SetNextItemWidth(150);
  if (ImGui::BeginCombo("module", std::string(module_name(state.plot_module)).c_str())) {
    for (ModuleKind m : modules)
      if (ImGui::Selectable(std::string(module_name(m)).c_str(), m == state.plot_module)) {
        state.plot_module = m;
        state.example.clear();
      }
    ImGui::EndCombo();
  }
  const std::vector<Parameter>& axes = module_parameters(state.plot_module);
  axis_choices(state, axes);
  const Parameter x = axes[state.plot_axes[0]], y = axes[state.plot_axes[1]];
  std::vector<PlotPoint> points;
  for (const ExampleRecord& e : contents.examples)
    if (e.module == state.plot_module) {
      const std::vector<ParameterRecord>& p = contents.parameters.at(e.id);
      points.push_back({&e, parameter_value(p, x), parameter_value(p, y)});
    }
  draw_plot(state, points, std::string(parameter_name(x)).c_str(),
            std::string(parameter_name(y)).c_str());
  ImGui::End();
}

}  // namespace penmime::editor
