// Parameter space: the examples of one module as points on two of its
// parameter axes, so gaps and duplicates in the coverage show at a glance.
// While the pen preview runs, it follows the figure's module and shows the
// figure's parameter point and its blend weights, now and over the last seconds.

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>
#include <vector>

#include "history_plot.h"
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

// The examples' mean parameter values: where the plot's other axes stand
// when no figure is moving.
ParameterValues mean_parameters(const Module& module) {
  ParameterValues mean{};
  for (const Example& e : module.examples)
    for (size_t d = 0; d < module.parameters.size(); ++d)
      mean[int(module.parameters[d])] += e.parameters[d] / float(module.examples.size());
  return mean;
}

// Where the label of the point at `s` goes: beside it, or as near above or
// below as it fits inside `plot` without covering a dot or a label already
// placed (examples on one line, e.g. all the straight walks at angle 0, would pile up).
ImVec2 label_place(std::vector<ImVec4>& placed, const ImVec4& plot, ImVec2 s, ImVec2 size) {
  const float step = size.y + 1;
  constexpr int kOffsets[] = {0, -1, 1, -2, 2, -3, 3, -4, 4, -5, 5, -6, 6};
  for (int k : kOffsets)
    for (float x : {s.x + 8, s.x - 8 - size.x}) {  // right of the point, else left
      const ImVec2 at(x, s.y - 7 + k * step);
      const ImVec4 box(at.x, at.y, at.x + size.x, at.y + size.y);
      if (box.x < plot.x || box.z > plot.z || box.y < plot.y || box.w > plot.w) continue;
      if (std::none_of(placed.begin(), placed.end(), [&](const ImVec4& o) {
            return box.x < o.z && o.x < box.z && box.y < o.w && o.y < box.w;
          })) {
        placed.push_back(box);
        return at;
      }
    }
  return ImVec2(s.x + 8, s.y - 7);  // no room anywhere: beside the point
}

// `current`: the preview figure's parameter point, if any; `coverage`: the
// fitted blend, once the set has been assembled.
void draw_plot(EditorState& state, const std::vector<PlotPoint>& points, const char* x_name,
               const char* y_name, const ImVec2* current, const Coverage* coverage, float height) {
  const ImVec2 size(ImGui::GetContentRegionAvail().x, std::max(height, 80.0f));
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
  if (current) {
    lo[0] = std::min<double>(lo[0], current->x), hi[0] = std::max<double>(hi[0], current->x);
    lo[1] = std::min<double>(lo[1], current->y), hi[1] = std::max<double>(hi[1], current->y);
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
  if (coverage)
    state.coverage_shading.draw(draw, state.document->revision(), *coverage, ImVec2(lo[0], lo[1]),
                                ImVec2(hi[0], hi[1]), ImVec2(origin.x + pad, origin.y + pad),
                                ImVec2(size.x - 2 * pad, size.y - 2 * pad));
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
  // The dots first, so that no dot covers a label; the labels keep off the dots too.
  std::vector<ImVec4> taken;  // x0, y0, x1, y1 of the dots and of the labels placed
  for (const PlotPoint& p : points) {
    const ImVec2 s = screen(p.x, p.y);
    const bool selected = p.example->name == state.example;
    draw->AddCircleFilled(s, selected ? 7.0f : 5.0f, module_color(p.example->module));
    if (selected) draw->AddCircle(s, 9, IM_COL32_WHITE, 0, 2);
    taken.push_back(ImVec4(s.x - 5, s.y - 5, s.x + 5, s.y + 5));
    const float dx = mouse.x - s.x, dy = mouse.y - s.y;
    if (dx * dx + dy * dy < 64) {
      ImGui::SetTooltip("%s\n%s %.3f\n%s %.3f", p.example->name.c_str(), x_name, p.x, y_name, p.y);
      if (clicked) select_example(state, *p.example);
    }
  }
  for (const PlotPoint& p : points) {
    const ImVec2 s = screen(p.x, p.y);
    const ImVec2 text = ImGui::CalcTextSize(p.example->name.c_str());
    const ImVec2 at = label_place(
        taken, ImVec4(origin.x, origin.y, origin.x + size.x, origin.y + size.y), s, text);
    const bool left = at.x < s.x;
    if (at.y != s.y - 7)  // moved off its point: a leader says whose it is
      draw->AddLine(ImVec2(left ? s.x - 4 : s.x + 4, s.y),
                    ImVec2(left ? at.x + text.x : at.x, at.y + 7), IM_COL32(150, 150, 150, 160));
    draw->AddText(at, IM_COL32(210, 210, 210, 255), p.example->name.c_str());
  }
  if (current) {
    const ImVec2 s = screen(current->x, current->y);
    const ImU32 white = IM_COL32_WHITE;
    draw->AddLine(ImVec2(s.x - 10, s.y), ImVec2(s.x + 10, s.y), white, 2);
    draw->AddLine(ImVec2(s.x, s.y - 10), ImVec2(s.x, s.y + 10), white, 2);
    draw->AddCircle(s, 6, white, 0, 2);
    draw->AddText(ImVec2(s.x + 9, s.y + 4), white, "figure");
  }
}

// The current blend weight of each example as a bar (a radial basis can give
// small negative weights: they go left of the zero line).
void weight_bars(const Module& module, std::span<const float> weights) {
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const float row = ImGui::GetTextLineHeight() + 2, width = ImGui::GetContentRegionAvail().x;
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float label = 110, zero = origin.x + label + 20, scale = width - label - 60;
  for (size_t e = 0; e < module.examples.size() && e < weights.size(); ++e) {
    const float y = origin.y + e * row;
    draw->AddText(
        ImVec2(origin.x, y), IM_COL32(200, 200, 200, 255), module.examples[e].name.c_str(),
        module.examples[e].name.c_str() + std::min<size_t>(module.examples[e].name.size(), 16));
    const float w = std::clamp(weights[e], -0.2f, 1.0f);
    draw->AddRectFilled(ImVec2(std::min(zero, zero + w * scale), y + 2),
                        ImVec2(std::max(zero, zero + w * scale), y + row - 2),
                        module_color(module.kind));
    char value[16];
    std::snprintf(value, sizeof value, "%.2f", weights[e]);
    draw->AddText(ImVec2(zero + std::max(w, 0.0f) * scale + 4, y), IM_COL32(170, 170, 170, 255),
                  value);
  }
  draw->AddLine(ImVec2(zero, origin.y), ImVec2(zero, origin.y + module.examples.size() * row),
                IM_COL32(120, 120, 125, 255));
  ImGui::Dummy(ImVec2(width, module.examples.size() * row));
}

// Every example's weight over the last seconds, one line each in its module colour.
void weight_history_plot(std::span<const History> history, ModuleKind module, float height) {
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 size(ImGui::GetContentRegionAvail().x, std::max(height, 40.0f));
  draw->AddRectFilled(origin, ImVec2(origin.x + size.x, origin.y + size.y),
                      IM_COL32(30, 31, 35, 255));
  // Weights from -0.2 (a radial basis gives small negative ones) to 1.1, inside a 3 px margin.
  const float lo = -0.2f, hi = 1.1f, margin = 3;
  const ImVec2 inner(origin.x, origin.y + margin), inner_size(size.x, size.y - 2 * margin);
  const float zero = inner.y + inner_size.y * hi / (hi - lo);
  draw->AddLine(ImVec2(origin.x, zero), ImVec2(origin.x + size.x, zero), IM_COL32(90, 90, 95, 255));
  for (size_t e = 0; e < history.size(); ++e) {
    // Hues around the module's colour tell the examples apart.
    const ImU32 color = module_color(module, 0.35f + 0.65f * float(e + 1) / float(history.size()));
    add_history_line(draw, history[e], inner, inner_size, lo, hi, color, 1.5f);
  }
  ImGui::Dummy(size);
}

}  // namespace

void parameter_space_panel(EditorState& state) {
  begin_panel(state.panel_layout, "Parameter space");
  if (!state.document || state.document->contents().examples.empty()) {
    ImGui::TextDisabled("No examples.");
    ImGui::End();
    return;
  }
  const SetContents& contents = state.document->contents();
  const Figure* figure = state.preview.active ? state.preview.preview.figure() : nullptr;
  // Follow the preview figure's module, else the selected example's; otherwise keep the chosen one.
  if (figure)
    state.plot_module = figure->module();
  else if (const ExampleRecord* e = selected_example(state))
    state.plot_module = e->module;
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
  const Module* module = figure ? figure->motion_set().find(state.plot_module) : nullptr;
  const ImVec2 current(figure ? figure->parameters()[int(x)] : 0,
                       figure ? figure->parameters()[int(y)] : 0);
  const float row = ImGui::GetTextLineHeight() + 2;
  const float below = module ? (module->examples.size() + 2) * row + 110 : 0;
  std::optional<Coverage> coverage;
  if (const MotionSet* set = state.preview.preview.motion_set())
    if (const Module* m = set->find(state.plot_module)) {
      coverage = Coverage{m, figure ? figure->parameters() : mean_parameters(*m), x, y};
      // The slice itself may lie outside the examples along the other axes.
      std::vector<Parameter> others;
      for (Parameter p : m->parameters)
        if (p != x && p != y) others.push_back(p);
      const bool slice_outside = extrapolation(*m, coverage->fixed, others).beyond_box > 0;
      // Wrapped: the panel is narrow by default.
      ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
      ImGui::TextWrapped("amber: negative weights; red: beyond the examples%s",
                         slice_outside ? "; other axes outside too" : "");
      ImGui::PopStyleColor();
    }
  draw_plot(state, points, std::string(parameter_name(x)).c_str(),
            std::string(parameter_name(y)).c_str(), module ? &current : nullptr,
            coverage ? &*coverage : nullptr, ImGui::GetContentRegionAvail().y - below);
  if (module) {
    ImGui::TextDisabled("blend weights");
    weight_bars(*module, figure->weights());
    ImGui::TextDisabled("weights, last %d s", int(History::kLength / History::kRate));
    weight_history_plot(state.preview.preview.weight_history(module->kind), module->kind,
                        ImGui::GetContentRegionAvail().y - 4);
  }
  ImGui::End();
}

}  // namespace penmime::editor
