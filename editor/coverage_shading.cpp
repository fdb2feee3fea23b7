#include "coverage_shading.h"

#include <algorithm>
#include <cmath>

#include "penmime/blend_weights.h"

namespace penmime::editor {

Extrapolation extrapolation(const Module& module, const ParameterValues& p,
                            std::span<const Parameter> along) {
  const BlendBasis& basis = module.basis;
  float q[kMaxBlendDims], weights[kMaxBlendExamples];
  float values[kMaxBlendDims];
  Extrapolation out;
  for (int d = 0; d < basis.dims; ++d) {
    values[d] = p[int(module.parameters[d])];
    q[d] = (values[d] - basis.offset[d]) * basis.scale[d];
    if (std::find(along.begin(), along.end(), module.parameters[d]) != along.end())
      out.beyond_box =
          std::max(out.beyond_box, (std::abs(q[d]) - kBlendExampleHalfWidth) / kBlendMargin);
  }
  blend_weights_unclamped(basis, values, weights);
  for (int e = 0; e < basis.examples; ++e)
    out.negative_weight = std::max(out.negative_weight, -weights[e]);
  return out;
}

// Amber where the blend leans on negative weights, red beyond the examples'
// range, where the runtime fades to convex weights and then clamps: the
// places a pen will not get what it asks for.
void CoverageShading::compute(const Coverage& c, ImVec2 lo, ImVec2 hi) {
  ParameterValues p = c.fixed;
  const Parameter axes[] = {c.x, c.y};
  for (int j = 0; j < kRows; ++j)
    for (int i = 0; i < kColumns; ++i) {
      p[int(c.x)] = lo.x + (hi.x - lo.x) * (i + 0.5f) / kColumns;
      p[int(c.y)] = hi.y - (hi.y - lo.y) * (j + 0.5f) / kRows;
      const Extrapolation e = extrapolation(*c.module, p, axes);
      ImU32 color = 0;
      if (e.beyond_box > 0)
        color = IM_COL32(200, 70, 60, int(40 + 50 * std::min(e.beyond_box, 1.0f)));
      else if (e.negative_weight > 0.05f)
        color = IM_COL32(220, 160, 50, int(25 + 70 * std::min(e.negative_weight / 0.3f, 1.0f)));
      colors_[j * kColumns + i] = color;
    }
}

void CoverageShading::draw(ImDrawList* draw, int revision, const Coverage& c, ImVec2 lo, ImVec2 hi,
                           ImVec2 corner, ImVec2 extent) {
  Key key{revision, c.module, c.x, c.y, {}, lo.x, lo.y, hi.x, hi.y};
  for (Parameter p : c.module->parameters)
    if (p != c.x && p != c.y) key.others[int(p)] = c.fixed[int(p)];
  if (!(key == key_)) {
    compute(c, lo, hi);
    key_ = key;
  }
  // A run of cells of one colour along a row is one rectangle: the same
  // picture, far fewer triangles for the rasteriser.
  const float w = extent.x / kColumns, h = extent.y / kRows;
  for (int j = 0; j < kRows; ++j)
    for (int i = 0; i < kColumns;) {
      const ImU32 color = colors_[j * kColumns + i];
      int end = i + 1;
      while (end < kColumns && colors_[j * kColumns + end] == color) ++end;
      if (color)
        draw->AddRectFilled(ImVec2(corner.x + i * w, corner.y + j * h),
                            ImVec2(corner.x + end * w, corner.y + (j + 1) * h), color);
      i = end;
    }
}

}  // namespace penmime::editor
