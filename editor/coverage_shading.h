#pragma once
// The parameter-space plot's coverage shading: over a grid of cells, how far
// the runtime's fitted blend extrapolates (amber: negative weights, red:
// beyond the examples' box). The grid is kept until what it depends on
// changes, since the figure's point moves every frame but the slice rarely does.

#include <imgui.h>

#include <array>
#include <span>

#include "gl.h"

#include "penmime/motion_engine.h"
#include "penmime/motion_set.h"

namespace penmime::editor {

// The module's fitted blend, with the values of the parameters that are not
// on the plot's axes.
struct Coverage {
  const Module* module;
  ParameterValues fixed;
  Parameter x, y;
};

// How far the runtime's blend extrapolates at `p` (Parameter order): the
// most negative cardinal weight (0 among the examples), and how far `p` lies
// beyond the examples' box along the parameters `along`, in units of the fade
// margin (past 1 the runtime clamps).
struct Extrapolation {
  float negative_weight = 0, beyond_box = 0;
};
Extrapolation extrapolation(const Module& module, const ParameterValues& p,
                            std::span<const Parameter> along);

// The cells are a small texture drawn as one image: on a software rasteriser
// a thousand rectangles cost a millisecond a frame, one textured quad nothing.
class CoverageShading {
 public:
  CoverageShading() = default;
  CoverageShading(const CoverageShading&) = delete;
  CoverageShading& operator=(const CoverageShading&) = delete;
  ~CoverageShading();

  // Draws the cells of `c` over the plot's range lo..hi (parameter units),
  // placed at `corner` with `extent` (pixels). `revision` is the document's:
  // a new one means a new blend, even at the same address.
  void draw(ImDrawList* draw, int revision, const Coverage& c, ImVec2 lo, ImVec2 hi, ImVec2 corner,
            ImVec2 extent);

 private:
  static constexpr int kColumns = 40, kRows = 30;
  struct Key {
    int revision = -1;
    const Module* module = nullptr;
    Parameter x{}, y{};
    ParameterValues others{};  // the module's parameters off the axes; 0 elsewhere
    float lo_x = 0, lo_y = 0, hi_x = 0, hi_y = 0;
    bool operator==(const Key&) const = default;
  };
  void compute(const Coverage& c, ImVec2 lo, ImVec2 hi);
  void upload();

  Key key_;
  GLuint texture_ = 0;  // made at the first draw, when there is a GL context
  std::array<ImU32, kColumns * kRows> colors_{};  // row-major, top row first; 0: no tint
};

}  // namespace penmime::editor
