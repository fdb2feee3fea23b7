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

CoverageShading::~CoverageShading() {
  if (texture_) glDeleteTextures(1, &texture_);
}

void CoverageShading::upload() {
  if (!texture_) {
    glGenTextures(1, &texture_);
    glBindTexture(GL_TEXTURE_2D, texture_);
    // Nearest: the cells keep their edges, as samples of the blend should.
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }
  glBindTexture(GL_TEXTURE_2D, texture_);
  // IM_COL32 keeps red in the lowest byte: RGBA bytes in memory.
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, kColumns, kRows, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               colors_.data());
  glBindTexture(GL_TEXTURE_2D, 0);
}

void CoverageShading::draw(ImDrawList* draw, int revision, const Coverage& c, ImVec2 lo, ImVec2 hi,
                           ImVec2 corner, ImVec2 extent) {
  Key key{revision, c.module, c.x, c.y, {}, lo.x, lo.y, hi.x, hi.y};
  for (Parameter p : c.module->parameters)
    if (p != c.x && p != c.y) key.others[int(p)] = c.fixed[int(p)];
  if (!(key == key_) || !texture_) {
    compute(c, lo, hi);
    upload();
    key_ = key;
  }
  draw->AddImage(ImTextureID(intptr_t(texture_)), corner,
                 ImVec2(corner.x + extent.x, corner.y + extent.y));
}

}  // namespace penmime::editor
