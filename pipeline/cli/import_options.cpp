#include <cmath>

#include "command.h"
#include "penmime/input_limits.h"
#include "penmime/pipeline/import.h"
#include "penmime/pipeline/set_integrity.h"

namespace penmime::cli {

void ImportOptions::add_to(CLI::App& command) {
  command.add_option("--units", units, "metres per file unit (overrides detection), e.g. 0.01")
      ->check(CLI::Validator(
          [](std::string& text) {
            double value = NAN;
            return CLI::detail::lexical_cast(text, value) ? metres_per_unit_problem(value)
                                                          : "expected a number, found " + text;
          },
          "METRES"));
  command.add_option("--up", up, "the file's up axis (overrides detection): +x -x +y -y +z -z");
  command.add_option("--forward", forward,
                     "the direction the figure faces in the file (overrides detection)");
}

static std::optional<Axis> axis_option(const std::optional<std::string>& text, const char* flag) {
  if (!text) return std::nullopt;
  const std::optional<Axis> axis = parse_axis(*text);
  if (!axis)
    throw UsageError(std::string(flag) + ": expected +x, -x, +y, -y, +z or -z, got '" + *text +
                     "'");
  return axis;
}

WorldFrameOptions ImportOptions::world_frame_options() const {
  WorldFrameOptions o;
  o.metres_per_unit = units;
  o.up = axis_option(up, "--up");
  o.forward = axis_option(forward, "--forward");
  return o;
}

NormalisedAsset import_normalised(const std::string& path, const ImportOptions& options, bool raw) {
  NormalisedAsset out{import_file(path), {}};
  if (raw) return out;  // the file's own units and axes: nothing to detect
  out.frame = detect_world_frame(out.asset, options.world_frame_options());
  apply_world_frame(out.asset, out.frame);
  // In metres now: the limits a set holds apply, as at set add.
  for (const Clip& clip : out.asset.clips) check_clip_values(clip, path);
  return out;
}

}  // namespace penmime::cli
