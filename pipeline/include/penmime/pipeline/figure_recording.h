#pragma once
// Writing what a figure shows as clip frames (`penmime run -o`, the editor's
// performance export).

#include "penmime/clip.h"
#include "penmime/figure.h"

namespace penmime {

// The figure's pose as frame `frame` of `clip` (which has the figure's
// skeleton and room for the frame): local transforms from the world ones, so
// the written motion is exactly what the figure showed.
void record_frame(const Figure& figure, Clip& clip, int frame);

}  // namespace penmime
