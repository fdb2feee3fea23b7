// Parameter space, as a blend-space editor shows it: the examples of one
// module as points on one or two of its parameter axes, the axes fixed by the
// examples' range, so gaps and duplicates in the coverage show at a glance.
// While the pen preview runs it follows the figure's module and shows the
// figure's parameter point; dragging in the plot drives the figure from
// there (the other parameters keep their values). The blend weights are
// listed heaviest first, filtered by name, with their last seconds below.

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <span>
#include <vector>

#include "elided_text.h"
#include "history_plot.h"
#include "panels.h"

namespace penmime::editor {
namespace {

struct PlotPoint {
  const ExampleRecord* example;
  double x, y;
};

// Parameter units to the plot's pixels and back, over fixed ranges.
struct PlotAxes {
  double lo[2], hi[2];
  ImVec2 corner, extent;  // the inner rectangle, pixels
  bool one_axis;          // a one-parameter module: the points on one line
  ImVec2 screen(double x, double y) const {
    const float sy = one_axis ? 0.5f : float((y - lo[1]) / (hi[1] - lo[1]));
    return ImVec2(corner.x + float((x - lo[0]) / (hi[0] - lo[0])) * extent.x,
                  corner.y + extent.y - sy * extent.y);
  }
  double value(int axis, float pixel) const {
    const double t =
        axis == 0 ? (pixel - corner.x) / extent.x : (corner.y + extent.y - pixel) / extent.y;
    return lo[axis] + std::clamp(t, 0.0, 1.0) * (hi[axis] - lo[axis]);
  }
};

double parameter_value(const std::vector<ParameterRecord>& parameters, Parameter p) {
  for (const ParameterRecord& r : parameters)
    if (r.name == p) return r.value;
  return 0;
}

// The axes' ranges from the examples alone, with a margin, so that the plot
// holds still while the figure moves; a flat axis gets a span of its unit's scale.
void fit_ranges(PlotAxes& axes, const std::vector<PlotPoint>& points, Parameter x, Parameter y) {
  for (int a = 0; a < 2; ++a) {
    double lo = 0, hi = 0;
    bool first = true;
    for (const PlotPoint& p : points) {
      const double v = a ? p.y : p.x;
      lo = first ? v : std::min(lo, v), hi = first ? v : std::max(hi, v), first = false;
    }
    // Speeds in m/s, heights in m; angles and leans in degrees.
    const Parameter p = a ? y : x;
    const double unit = p == Parameter::speed || p == Parameter::height ? 0.2 : 10;
    const double margin = std::max((hi - lo) * 0.12, unit / 2);
    axes.lo[a] = lo - margin, axes.hi[a] = hi + margin;
  }
}

// Where the label of the point at `s` goes: beside it, or as near above or
// below as it fits inside `plot` without covering a dot or a label already
// placed; nullopt when there is no such place (the tooltip names it).
std::optional<ImVec2> label_place(std::vector<ImVec4>& placed, const ImVec4& plot, ImVec2 s,
                                  ImVec2 size) {
  const float step = size.y + 1;
  constexpr int kOffsets[] = {0, -1, 1, -2, 2, -3, 3, -4, 4};
  for (int k : kOffsets)
    for (float x : {s.x + 8, s.x - 8 - size.x}) {  // right of the point, else left
      const ImVec2 at(x, s.y - size.y / 2 + k * step);
      const ImVec4 box(at.x, at.y, at.x + size.x, at.y + size.y);
      if (box.x < plot.x || box.z > plot.z || box.y < plot.y || box.w > plot.w) continue;
      if (std::none_of(placed.begin(), placed.end(), [&](const ImVec4& o) {
            return box.x < o.z && o.x < box.z && box.y < o.w && o.y < box.w;
          })) {
        placed.push_back(box);
        return at;
      }
    }
  return std::nullopt;
}

void axis_labels(ImDrawList* draw, const PlotAxes& axes, const char* x_name, const char* y_name) {
  const ImU32 grey = IM_COL32(170, 170, 170, 255), axis = IM_COL32(90, 90, 95, 255);
  const ImVec2 zero = axes.screen(0, 0);
  const float right = axes.corner.x + axes.extent.x, bottom = axes.corner.y + axes.extent.y;
  if (zero.x > axes.corner.x && zero.x < right)
    draw->AddLine(ImVec2(zero.x, axes.corner.y), ImVec2(zero.x, bottom), axis);
  if (!axes.one_axis && zero.y > axes.corner.y && zero.y < bottom)
    draw->AddLine(ImVec2(axes.corner.x, zero.y), ImVec2(right, zero.y), axis);
  if (axes.one_axis) draw->AddLine(ImVec2(axes.corner.x, zero.y), ImVec2(right, zero.y), axis);
  char text[64];
  std::snprintf(text, sizeof text, "%s %.2f..%.2f", x_name, axes.lo[0], axes.hi[0]);
  draw->AddText(ImVec2(axes.corner.x, bottom + 4), grey, text);
  if (axes.one_axis) return;
  std::snprintf(text, sizeof text, "%s %.2f..%.2f", y_name, axes.lo[1], axes.hi[1]);
  draw->AddText(ImVec2(axes.corner.x - 20, axes.corner.y - 20), grey, text);
}

// The examples' dots, then their labels where they fit (matching `filter`).
void example_points(EditorState& state, ImDrawList* draw, const PlotAxes& axes,
                    const std::vector<PlotPoint>& points, const ImGuiTextFilter& filter,
                    const ImVec4& plot, bool clicked, const char* x_name, const char* y_name) {
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  std::vector<ImVec4> taken;  // x0, y0, x1, y1 of the dots and of the labels placed
  for (const PlotPoint& p : points) {
    const ImVec2 s = axes.screen(p.x, p.y);
    const bool selected = p.example->name == state.example;
    const bool shown = filter.PassFilter(p.example->name.c_str());
    draw->AddCircleFilled(s, selected ? 7.0f : 5.0f,
                          module_color(p.example->module, shown ? 1 : 0.3f));
    if (selected) draw->AddCircle(s, 9, IM_COL32_WHITE, 0, 2);
    taken.push_back(ImVec4(s.x - 5, s.y - 5, s.x + 5, s.y + 5));
    name_rect(state.widgets, "Parameter space/example " + p.example->name, ImVec2(s.x - 5, s.y - 5),
              ImVec2(s.x + 5, s.y + 5));
    const float dx = mouse.x - s.x, dy = mouse.y - s.y;
    if (dx * dx + dy * dy < 64) {
      if (axes.one_axis)
        ImGui::SetTooltip("%s\n%s %.3f", p.example->name.c_str(), x_name, p.x);
      else
        ImGui::SetTooltip("%s\n%s %.3f\n%s %.3f", p.example->name.c_str(), x_name, p.x, y_name,
                          p.y);
      if (clicked) select_example(state, *p.example);
    }
  }
  for (const PlotPoint& p : points) {
    if (!filter.PassFilter(p.example->name.c_str())) continue;
    const ImVec2 s = axes.screen(p.x, p.y);
    const ImVec2 text = ImGui::CalcTextSize(p.example->name.c_str());
    const std::optional<ImVec2> at = label_place(taken, plot, s, text);
    if (!at) continue;  // no room: the tooltip names it
    const bool left = at->x < s.x;
    if (std::abs(at->y + text.y / 2 - s.y) > 1)  // moved off its point: a leader says whose it is
      draw->AddLine(ImVec2(left ? s.x - 4 : s.x + 4, s.y),
                    ImVec2(left ? at->x + text.x : at->x, at->y + text.y / 2),
                    IM_COL32(150, 150, 150, 160));
    draw->AddText(*at, IM_COL32(210, 210, 210, 255), p.example->name.c_str());
  }
}

// The figure's parameter point: a cross, held at the frame's edge when outside the axes.
void figure_point(ImDrawList* draw, const PlotAxes& axes, ImVec2 value, bool driven) {
  ImVec2 s = axes.screen(value.x, value.y);
  s.x = std::clamp(s.x, axes.corner.x, axes.corner.x + axes.extent.x);
  s.y = std::clamp(s.y, axes.corner.y, axes.corner.y + axes.extent.y);
  const ImU32 color = driven ? IM_COL32(120, 255, 140, 255) : IM_COL32_WHITE;
  draw->AddLine(ImVec2(s.x - 10, s.y), ImVec2(s.x + 10, s.y), color, 2);
  draw->AddLine(ImVec2(s.x, s.y - 10), ImVec2(s.x, s.y + 10), color, 2);
  draw->AddCircle(s, 6, color, 0, 2);
}

// Pressing in the plot away from the dots and dragging drives the figure
// from the plot: the axes' parameters under the mouse, the others as they were.
void drive_from_plot(EditorState& state, const PlotAxes& axes, Parameter x, Parameter y,
                     const Figure* figure, bool on_dot) {
  PreviewState& p = state.preview;
  if (!figure || !ImGui::IsItemActive()) {
    p.plot_drive.reset();
    return;
  }
  if (ImGui::IsItemActivated() && !on_dot)
    p.plot_drive = PlotDrive{state.plot_module, figure->parameters()};
  if (!p.plot_drive) return;
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  p.plot_drive->module = state.plot_module;
  p.plot_drive->parameters[int(x)] = float(axes.value(0, mouse.x));
  if (!axes.one_axis) p.plot_drive->parameters[int(y)] = float(axes.value(1, mouse.y));
}

struct PlotRequest {
  Parameter x, y;
  bool one_axis;
  const Figure* figure;  // the preview's, when the set has the plotted module, or nullptr
  const Coverage* coverage;
  float height;
};

void draw_plot(EditorState& state, const std::vector<PlotPoint>& points, const PlotRequest& r,
               const ImGuiTextFilter& filter) {
  const ImVec2 size(ImGui::GetContentRegionAvail().x, std::max(r.height, 80.0f));
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->AddRectFilled(origin, ImVec2(origin.x + size.x, origin.y + size.y),
                      IM_COL32(30, 31, 35, 255));
  ImGui::InvisibleButton("plot", size);
  name_item(state.widgets, "Parameter space/plot");
  const float pad = 24;
  PlotAxes axes{{},
                {},
                ImVec2(origin.x + pad, origin.y + pad),
                ImVec2(size.x - 2 * pad, size.y - 2 * pad),
                r.one_axis};
  fit_ranges(axes, points, r.x, r.y);
  const std::string x_name(parameter_name(r.x)), y_name(parameter_name(r.y));
  // A press on a dot selects its example; anywhere else it takes the figure.
  bool on_dot = false;
  for (const PlotPoint& p : points) {
    const ImVec2 s = axes.screen(p.x, p.y), m = ImGui::GetIO().MousePos;
    on_dot |= (m.x - s.x) * (m.x - s.x) + (m.y - s.y) * (m.y - s.y) < 64;
  }
  const bool clicked = ImGui::IsItemClicked();
  drive_from_plot(state, axes, r.x, r.y, r.figure, on_dot);
  if (r.coverage && !r.one_axis)
    state.coverage_shading.draw(
        draw, state.document->revision(), *r.coverage, ImVec2(float(axes.lo[0]), float(axes.lo[1])),
        ImVec2(float(axes.hi[0]), float(axes.hi[1])), axes.corner, axes.extent);
  axis_labels(draw, axes, x_name.c_str(), y_name.c_str());
  const ImVec4 plot(origin.x, origin.y, origin.x + size.x, origin.y + size.y);
  example_points(state, draw, axes, points, filter, plot, clicked && on_dot, x_name.c_str(),
                 y_name.c_str());
  if (r.figure && (r.figure->module() == state.plot_module || state.preview.plot_drive)) {
    const ParameterValues& v =
        state.preview.plot_drive ? state.preview.plot_drive->parameters : r.figure->parameters();
    figure_point(draw, axes, ImVec2(v[int(r.x)], v[int(r.y)]),
                 state.preview.plot_drive.has_value());
  }
}

// The blend weights, heaviest first, of the examples whose names pass `filter`,
// in a list that scrolls.
void weight_list(EditorState& state, const Module& module, std::span<const float> weights,
                 const ImGuiTextFilter& filter, float height) {
  std::vector<int> order;
  for (int e = 0; e < int(module.examples.size()) && e < int(weights.size()); ++e)
    if (filter.PassFilter(module.examples[e].name.c_str())) order.push_back(e);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return std::abs(weights[a]) > std::abs(weights[b]); });
  ImGui::BeginChild("weights", ImVec2(0, std::max(height, 60.0f)), true);
  name_item(state.widgets, "Parameter space/weights");
  const float width = ImGui::GetContentRegionAvail().x, label = std::min(width * 0.45f, 160.0f);
  ImDrawList* draw = ImGui::GetWindowDrawList();
  ImGuiListClipper clipper;
  clipper.Begin(int(order.size()));
  while (clipper.Step())
    for (int row = clipper.DisplayStart; row < clipper.DisplayEnd; ++row) {
      const int e = order[row];
      const std::string& name = module.examples[e].name;
      const ImVec2 at = ImGui::GetCursorScreenPos();
      text_elided(name, label);
      const float zero = at.x + label + 20, scale = width - label - 60;
      const float w = std::clamp(weights[e], -0.2f, 1.0f);
      const float h = ImGui::GetTextLineHeight();
      draw->AddRectFilled(ImVec2(std::min(zero, zero + w * scale), at.y + 2),
                          ImVec2(std::max(zero, zero + w * scale), at.y + h - 2),
                          module_color(module.kind));
      draw->AddLine(ImVec2(zero, at.y), ImVec2(zero, at.y + h), IM_COL32(120, 120, 125, 255));
      char value[16];
      std::snprintf(value, sizeof value, "%.2f", weights[e]);
      draw->AddText(ImVec2(zero + std::max(w, 0.0f) * scale + 4, at.y),
                    IM_COL32(170, 170, 170, 255), value);
    }
  ImGui::EndChild();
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

// The modules the set has examples of, in the order of their first example.
std::vector<ModuleKind> modules_of(const SetContents& contents) {
  std::vector<ModuleKind> modules;
  for (const ExampleRecord& e : contents.examples)
    if (std::find(modules.begin(), modules.end(), e.module) == modules.end())
      modules.push_back(e.module);
  return modules;
}

void module_choice(EditorState& state, const std::vector<ModuleKind>& modules) {
  ImGui::SetNextItemWidth(150);
  const bool choosing =
      ImGui::BeginCombo("module", std::string(module_name(state.plot_module)).c_str());
  name_item(state.widgets, "Parameter space/module");
  if (!choosing) return;
  for (ModuleKind m : modules) {
    const std::string name(module_name(m));
    if (ImGui::Selectable(name.c_str(), m == state.plot_module)) {
      state.plot_module = m;
      state.example.clear();
    }
    name_item(state.widgets, "Parameter space/module/" + name);
  }
  ImGui::EndCombo();
}

// The plotted parameters of the module: its own axes, remembered per module.
// Their combos share a line of their own, so that a narrow panel holds both.
std::pair<Parameter, Parameter> axis_choices(EditorState& state,
                                             const std::vector<Parameter>& parameters) {
  std::string names;
  for (Parameter p : parameters) names += std::string(parameter_name(p)) + '\0';
  int* axes = state.plot_axes[int(state.plot_module)];
  const int n = int(parameters.size()), shown = std::min(n, 2);
  const ImGuiStyle& style = ImGui::GetStyle();
  const float label = ImGui::CalcTextSize("x").x + style.ItemInnerSpacing.x;
  const float width =
      (ImGui::GetContentRegionAvail().x - shown * label - (shown - 1) * style.ItemSpacing.x) /
      shown;
  for (int a = 0; a < shown; ++a) {
    axes[a] = std::clamp(axes[a], 0, n - 1);
    if (a > 0) ImGui::SameLine();
    ImGui::SetNextItemWidth(width);
    combo(state.widgets, a ? "Parameter space/y" : "Parameter space/x", a ? "y" : "x", &axes[a],
          names.c_str());
  }
  return {parameters[axes[0]], parameters[axes[n > 1 ? 1 : 0]]};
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

}  // namespace

void parameter_space_panel(EditorState& state) {
  begin_panel(state.panel_layout, "Parameter space");
  if (!state.document || state.document->contents().examples.empty()) {
    ImGui::TextDisabled("No examples.");
    end_panel();
    return;
  }
  const SetContents& contents = state.document->contents();
  const Figure* figure = state.preview.active ? state.preview.preview.figure() : nullptr;
  // Follow the preview figure into each module it enters (a module chosen
  // meanwhile stays, to be dragged), else the selected example's module.
  if (figure && figure->module() != state.plot_followed) {
    state.plot_module = state.plot_followed = figure->module();
  } else if (const ExampleRecord* e = figure ? nullptr : selected_example(state)) {
    state.plot_module = e->module;
  }
  const std::vector<ModuleKind> modules = modules_of(contents);
  if (std::find(modules.begin(), modules.end(), state.plot_module) == modules.end())
    state.plot_module = modules.front();
  module_choice(state, modules);
  const std::vector<Parameter>& parameters = module_parameters(state.plot_module);
  const auto [x, y] = axis_choices(state, parameters);
  ImGuiTextFilter& filter = state.plot_filter;
  filter.Draw("filter", ImGui::GetContentRegionAvail().x - 40);
  name_item(state.widgets, "Parameter space/filter");
  std::vector<PlotPoint> points;
  for (const ExampleRecord& e : contents.examples)
    if (e.module == state.plot_module) {
      const std::vector<ParameterRecord>& p = contents.parameters.at(e.id);
      points.push_back({&e, parameter_value(p, x), parameter_value(p, y)});
    }
  const Module* module = figure ? figure->motion_set().find(state.plot_module) : nullptr;
  const bool figure_here = module && figure->module() == state.plot_module;
  std::optional<Coverage> coverage;
  if (const MotionSet* set = state.preview.preview.motion_set())
    if (const Module* m = set->find(state.plot_module)) {
      coverage = Coverage{m, figure_here ? figure->parameters() : mean_parameters(*m), x, y};
      ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
      ImGui::TextWrapped("%s", figure ? "amber: negative weights; red: beyond the examples; "
                                        "drag in the plot to drive the figure"
                                      : "amber: negative weights; red: beyond the examples");
      ImGui::PopStyleColor();
    }
  const float room = ImGui::GetContentRegionAvail().y;
  const float below = figure_here ? std::min(room * 0.45f, 330.0f) : 0;
  draw_plot(state, points,
            {x, y, parameters.size() == 1, module ? figure : nullptr,
             coverage ? &*coverage : nullptr, room - below},
            filter);
  if (figure_here) {
    const float history = std::min(below * 0.3f, 80.0f);
    ImGui::TextDisabled("blend weights, heaviest first");
    weight_list(state, *module, figure->weights(), filter,
                below - history - 2 * ImGui::GetTextLineHeightWithSpacing());
    ImGui::TextDisabled("weights, last %d s", int(History::kLength / History::kRate));
    weight_history_plot(state.preview.preview.weight_history(module->kind), module->kind,
                        ImGui::GetContentRegionAvail().y - 4);
  }
  end_panel();
}

}  // namespace penmime::editor
