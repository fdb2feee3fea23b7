// `penmime retarget IN --to TARGET -o OUT [--map MAP.json]`: a clip moved
// onto another skeleton (DESIGN §4, borrowing), for users who want only that.

#include <cstdio>
#include <filesystem>

#include "command.h"
#include "penmime/pipeline/bvh.h"
#include "penmime/pipeline/file_write.h"
#include "penmime/pipeline/gltf_writer.h"
#include "penmime/pipeline/set_borrow.h"
#include "penmime/pipeline/set_edits.h"
#include "penmime/pipeline/set_integrity.h"

namespace penmime::cli {
namespace {

namespace fs = std::filesystem;

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

bool is_set(const std::string& path) {
  return path.ends_with(".pmset.sqlite");
}

RetargetProfile profile_of(const std::string& path, const std::string& map,
                           const std::string& origin) {
  if (is_set(path)) {
    MotionSetDb set = MotionSetDb::open(path, false);
    return set_profile(set, map, origin);
  }
  const NormalisedAsset target = import_normalised(path, {}, false);
  try {
    return make_profile(target.asset.clips.front(), map, origin);
  } catch (const std::invalid_argument& e) {
    throw UsageError(path + ": " + e.what());
  }
}

std::string length_text(float metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g m", metres);
  return text;
}

}  // namespace

void add_retarget_command(CLI::App& app, CommandBody& body) {
  struct Args {
    std::string input, target, output, map, clip;
    ImportOptions import;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("retarget", "move a clip onto another skeleton");
  cmd->add_option("IN", a->input, "a .bvh, .gltf or .glb file")->required();
  cmd->add_option("--to", a->target, "the skeleton: a .bvh, .gltf, .glb or .pmset.sqlite file")
      ->required();
  cmd->add_option("-o,--output", a->output, "the .bvh or .glb file to write")
      ->required()
      ->check(kOutputPath);
  cmd->add_option("--map", a->map, "joint-map override: {\"source\": {...}, \"target\": {...}}");
  cmd->add_option("--clip", a->clip, "the clip of IN to retarget (default: the first)");
  a->import.add_to(*cmd);
  cmd->callback([a, &body] {
    body = [a] {
      const std::string ext = lower_extension(a->output);
      if (ext != ".bvh" && ext != ".glb")
        throw UsageError("-o: expected a .bvh or .glb file, found '" + a->output + "'");
      check_output_path(a->output, {a->input, a->target, a->map});
      const MapOverride map = a->map.empty() ? MapOverride{} : read_map_override(a->map);
      const NormalisedAsset in = import_normalised(a->input, a->import, false);
      const Clip* clip = &in.asset.clips.front();
      if (!a->clip.empty()) {
        clip = nullptr;
        for (const Clip& c : in.asset.clips)
          if (c.name == a->clip) clip = &c;
        if (!clip) throw UsageError(a->input + ": no clip named '" + a->clip + "'");
      }
      const std::string origin = map.origin.empty() ? "the map" : map.origin;
      RetargetProfile from;
      try {
        from = make_profile(*clip, map.source, origin + " (source)");
      } catch (const std::invalid_argument& e) {
        throw UsageError(a->input + ": " + e.what());
      }
      const RetargetProfile to = profile_of(a->target, map.target, origin + " (target)");
      // Legs of (nearly) no length scale the body's path by an unbounded
      // ratio: NaN, or kilometres, which penmime then refuses to read.
      const double ratio = double(to.leg_length) / from.leg_length;
      if (const std::string problem = leg_ratio_problem(ratio); !problem.empty())
        throw UsageError(a->input + ": cannot retarget onto " + a->target + ": " + problem +
                         " (legs of " + length_text(from.leg_length) + " and " +
                         length_text(to.leg_length) + ")");
      const Clip out = retarget_clip(*clip, from, to);
      if (const std::string problem = clip_values_problem(out); !problem.empty())
        throw UsageError(a->input + ": cannot retarget onto " + a->target +
                         ": the result would have " + problem);
      if (ext == ".bvh")
        write_bvh(out, a->output);
      else
        write_glb(out, a->output);
      const RetargetQuality q = measure_retarget(*clip, out, from, to);
      std::printf("retargeted '%s' (%d frames) onto %s: leg ratio %.3f\n", clip->name.c_str(),
                  out.frame_count, a->target.c_str(), q.leg_ratio);
      std::printf(
          "  contacts %d: feet off the ground %.2f cm max (source %.2f), slide %.3f cm mean, "
          "%.3f max (source %.3f)\n",
          q.contacts, q.contact_height_cm_max, q.source_contact_height_cm_max, q.slide_cm_mean,
          q.slide_cm_max, q.source_slide_cm_mean);
      std::printf(
          "  frames with changed bone lengths: %d; pelvis height off the scaled source by %.2f %% "
          "max\n",
          q.frames_with_changed_bones, q.pelvis_height_error_percent_max);
      std::printf("wrote %s\n", a->output.c_str());
      return 0;
    };
  });
}

}  // namespace penmime::cli
