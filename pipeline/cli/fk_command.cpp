// `penmime fk FILE`: world joint positions, one JSON line per frame (DESIGN §8).

#include <charconv>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "command.h"
#include "penmime/forward_kinematics.h"

namespace penmime::cli {
namespace {

struct FkArgs {
  std::string file;
  std::optional<std::string> clip;  // the first clip when not given
  std::string frames;
  bool raw = false;
  ImportOptions import;
};

const Clip& select_clip(const Asset& asset, const std::optional<std::string>& given) {
  if (!given) return asset.clips.front();
  const std::string& wanted = *given;
  for (const Clip& c : asset.clips)
    if (c.name == wanted) return c;
  int index = -1;
  const auto [end, ec] = std::from_chars(wanted.data(), wanted.data() + wanted.size(), index);
  if (ec == std::errc() && end == wanted.data() + wanted.size() && index >= 0 &&
      index < static_cast<int>(asset.clips.size()))
    return asset.clips[index];
  std::string names;
  for (const Clip& c : asset.clips) names += (names.empty() ? "" : ", ") + c.name;
  throw UsageError("--clip: no clip '" + wanted + "' in " + asset.path + " (clips: " + names + ")");
}

// "A:B" (inclusive; either side may be empty) into a frame range of the clip.
std::pair<int, int> parse_frame_range(const std::string& text, int frame_count) {
  if (text.empty()) return {0, frame_count - 1};
  const size_t colon = text.find(':');
  auto number = [&](std::string_view s, int fallback) {
    if (s.empty()) return fallback;
    int v = -1;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || v < 0)
      throw UsageError("--frames: expected A:B with frame numbers, got '" + text + "'");
    return v;
  };
  const std::string_view t(text);
  const int a = number(colon == std::string::npos ? t : t.substr(0, colon), 0);
  const int b = colon == std::string::npos ? a : number(t.substr(colon + 1), frame_count - 1);
  if (a > b || b >= frame_count)
    throw UsageError("--frames: " + text +
                     " is outside the clip's frames 0:" + std::to_string(frame_count - 1));
  return {a, b};
}

// Rounded to a micrometre (metres) so the output reads cleanly and diffs well.
double rounded(float v) {
  return std::round(static_cast<double>(v) * 1e6) / 1e6;
}

int run_fk(const FkArgs& args) {
  const NormalisedAsset n = import_normalised(args.file, args.import, args.raw);
  const Clip& clip = select_clip(n.asset, args.clip);
  const auto [first, last] = parse_frame_range(args.frames, clip.frame_count);
  Pose pose;
  pose.resize(clip.joint_count(), clip.has_scales());
  std::vector<Eigen::Affine3f> world(clip.joint_count());
  // The line is assembled by hand: an ordered_json object looks each key up
  // as it is added, quadratic in joints (20 s a frame for 10^5 joints).
  std::vector<std::string> keys;
  for (const std::string& name : clip.skeleton.names)
    keys.push_back(json_text(nlohmann::json(name)) + ":");
  for (int f = first; f <= last; ++f) {
    frame_pose(clip, f, pose);
    forward_kinematics(clip.skeleton, pose, clip.root_parent, world);
    std::string text = "{\"frame\":" + std::to_string(f) + ",\"t\":" +
                       nlohmann::json(std::round(f * clip.frame_time * 1e6) / 1e6).dump() +
                       ",\"joints\":{";
    for (int j = 0; j < clip.joint_count(); ++j) {
      const Eigen::Vector3f p = world[j].translation();
      text += (j ? "," : "") + keys[j] +
              nlohmann::json::array({rounded(p.x()), rounded(p.y()), rounded(p.z())}).dump();
    }
    text += "}}";
    std::fwrite(text.data(), 1, text.size(), stdout);
    std::fputc('\n', stdout);
  }
  return std::fflush(stdout) == 0 ? 0 : 1;
}

}  // namespace

void add_fk_command(CLI::App& app, CommandBody& body) {
  auto args = std::make_shared<FkArgs>();
  CLI::App* cmd = app.add_subcommand("fk", "world joint positions as JSON lines");
  cmd->add_option("FILE", args->file, "a .bvh, .gltf or .glb file")->required();
  cmd->add_option("--clip", args->clip, "clip name or index (default: the first clip)");
  cmd->add_option("--frames", args->frames, "frames A:B, inclusive (default: all)");
  cmd->add_flag("--raw", args->raw, "the file's own units and axes, no conversion");
  args->import.add_to(*cmd);
  cmd->callback([args, &body] { body = [args] { return run_fk(*args); }; });
}

}  // namespace penmime::cli
