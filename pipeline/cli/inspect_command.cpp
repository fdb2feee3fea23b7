// `penmime inspect FILE`: what a motion file holds and how penmime reads it.

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "command.h"
#include "penmime/pipeline/body_root.h"
#include "penmime/pipeline/retarget.h"

namespace penmime::cli {
namespace {

struct InspectArgs {
  std::string file;
  bool json = false, roles = false;
  ImportOptions import;
};

const char* format_name(SourceFormat f) {
  return f == SourceFormat::bvh ? "bvh" : "gltf";
}

struct MeshSummary {
  size_t primitives = 0, skinned = 0, vertices = 0, triangles = 0;
};

MeshSummary summarise_meshes(const Asset& a) {
  MeshSummary m;
  m.primitives = a.meshes.size();
  for (const MeshPrimitive& p : a.meshes) {
    m.vertices += p.positions.size();
    m.triangles += p.indices.size() / 3;
    m.skinned += !p.joints.empty();
  }
  return m;
}

// The body root and why; the joints above it and in which clips they move.
struct BodyRootSummary {
  BodyRoot root;
  std::vector<std::string> above;
  std::string motion_above;
};

BodyRootSummary summarise_body_root(const Asset& a) {
  const Skeleton& s = a.skeleton();
  BodyRootSummary out{find_body_root(s), {}, ""};
  for (int j = s.parents[out.root.joint]; j >= 0; j = s.parents[j])
    out.above.insert(out.above.begin(), s.names[j]);
  if (out.above.empty()) return out;
  size_t moving = 0;
  std::string example;
  for (const Clip& c : a.clips)
    if (!moving_joints_above(c, out.root.joint).empty() && moving++ == 0) example = c.name;
  out.motion_above = moving == 0 ? "static in every clip"
                                 : "moving in " + std::to_string(moving) + " of " +
                                       std::to_string(a.clips.size()) + " clips (e.g. '" + example +
                                       "'): the pelvis's world position still counts";
  return out;
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

nlohmann::ordered_json inspect_json(const NormalisedAsset& n) {
  const Asset& a = n.asset;
  const Skeleton& s = a.skeleton();
  nlohmann::ordered_json j;
  j["file"] = a.path;
  j["format"] = format_name(a.format);
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(a.content_hash));
  j["content_hash"] = hash;
  nlohmann::ordered_json joints = nlohmann::ordered_json::array();
  for (int k = 0; k < s.joint_count(); ++k)
    joints.push_back(
        {{"name", s.names[k]},
         {"parent", s.parents[k] < 0 ? nlohmann::ordered_json()
                                     : nlohmann::ordered_json(s.names[s.parents[k]])}});
  j["joint_count"] = s.joint_count();
  j["joints"] = joints;
  const BodyRootSummary root = summarise_body_root(a);
  j["body_root"] = {{"joint", s.names[root.root.joint]},
                    {"reason", root.root.reason},
                    {"above", root.above},
                    {"above_motion", root.motion_above}};
  nlohmann::ordered_json clips = nlohmann::ordered_json::array();
  for (const Clip& c : a.clips)
    clips.push_back({{"name", c.name},
                     {"frames", c.frame_count},
                     {"fps", c.fps()},
                     {"duration_s", c.duration()}});
  j["clips"] = clips;
  j["units"] = {{"name", n.frame.units},
                {"metres_per_unit", n.frame.metres_per_unit},
                {"reason", n.frame.units_reason}};
  j["axes"] = {{"up", axis_name(n.frame.up)},
               {"forward", axis_name(n.frame.forward)},
               {"reason", n.frame.axes_reason}};
  j["standing_height_m"] = n.frame.standing_height_m;
  if (a.format == SourceFormat::gltf) {
    const MeshSummary m = summarise_meshes(a);
    j["meshes"] = {{"primitives", m.primitives},
                   {"skinned_primitives", m.skinned},
                   {"vertices", m.vertices},
                   {"triangles", m.triangles}};
    j["skin_joints"] = a.inverse_bind_matrices.size();
  }
  return j;
}

// Depth first, children in joint order: linear in joints, and without
// recursion, so neither a flat nor a deep hierarchy costs more than its size.
void print_hierarchy(const Skeleton& s) {
  std::vector<std::vector<int>> children(s.joint_count());
  for (int j = s.joint_count() - 1; j > 0; --j) children[s.parents[j]].push_back(j);
  std::vector<std::pair<int, int>> stack{{0, 0}};  // joint, depth; children reversed above
  while (!stack.empty()) {
    const auto [joint, depth] = stack.back();
    stack.pop_back();
    std::cout << "  " << std::string(2 * depth, ' ') << s.names[joint] << "\n";
    for (const int c : children[joint]) stack.emplace_back(c, depth + 1);
  }
}

void print_text(const NormalisedAsset& n) {
  const Asset& a = n.asset;
  const Skeleton& s = a.skeleton();
  std::printf("%s\n  format: %s\n", a.path.c_str(), format_name(a.format));
  std::printf("  units: %s (%.6g m per unit) — %s\n", n.frame.units.c_str(),
              n.frame.metres_per_unit, n.frame.units_reason.c_str());
  std::printf("  axes: up %s, forward %s — %s\n", axis_name(n.frame.up).c_str(),
              axis_name(n.frame.forward).c_str(), n.frame.axes_reason.c_str());
  std::printf("  standing height: %.3f m\n", n.frame.standing_height_m);
  std::printf("joints: %d\n", s.joint_count());
  std::fflush(stdout);
  print_hierarchy(s);
  const BodyRootSummary root = summarise_body_root(a);
  std::printf("body root: %s — %s", s.names[root.root.joint].c_str(), root.root.reason.c_str());
  if (!root.above.empty())
    std::printf("; above it: %s, %s", joined(root.above).c_str(), root.motion_above.c_str());
  std::printf("\n");
  std::printf("clips: %zu\n", a.clips.size());
  for (const Clip& c : a.clips)
    std::printf("  %-24s %6d frames  %8.3f fps  %8.3f s\n", c.name.c_str(), c.frame_count, c.fps(),
                c.duration());
  if (a.format == SourceFormat::gltf) {
    const MeshSummary m = summarise_meshes(a);
    std::printf("meshes: %zu primitives (%zu skinned), %zu vertices, %zu triangles\n", m.primitives,
                m.skinned, m.vertices, m.triangles);
    std::printf("skin: %zu joints with inverse bind matrices\n", a.inverse_bind_matrices.size());
  }
}

// The joint map retargeting finds (`--roles`), and the reference it measures from.
int print_roles(const NormalisedAsset& n, bool json) {
  RetargetProfile p;
  try {
    p = make_profile(n.asset.clips.front());
  } catch (const std::invalid_argument& e) {
    throw UsageError(n.asset.path + ": " + e.what());
  }
  const Skeleton& s = p.skeleton;
  if (json) {
    nlohmann::ordered_json j;
    j["file"] = n.asset.path;
    j["method"] = p.roles.method;
    j["roles"] = nlohmann::ordered_json::parse(roles_json(p.roles, s));
    j["reference"] = p.base_source;
    j["leg_length_m"] = p.leg_length;
    std::cout << json_text(j, 2) << "\n";
    return 0;
  }
  std::printf("%s: joint roles by %s; reference pose: %s; leg length %.3f m\n",
              n.asset.path.c_str(), p.roles.method.c_str(), p.base_source.c_str(), p.leg_length);
  for (const auto& [role, joint] : p.roles.entries())
    std::printf("  %-16s %s\n", role.c_str(), s.names[joint].c_str());
  for (const std::string& role : role_names())
    if (role != "spine" && p.roles.joint(role) < 0) std::printf("  %-16s (none)\n", role.c_str());
  return 0;
}

}  // namespace

void add_inspect_command(CLI::App& app, CommandBody& body) {
  auto args = std::make_shared<InspectArgs>();
  CLI::App* cmd = app.add_subcommand("inspect", "skeleton, clips, fps, duration, height, units");
  cmd->add_option("FILE", args->file, "a .bvh, .gltf or .glb file")->required();
  cmd->add_flag("--json", args->json, "print JSON");
  cmd->add_flag("--roles", args->roles, "the joint map retargeting finds (pelvis, spine, legs...)");
  args->import.add_to(*cmd);
  cmd->callback([args, &body] {
    body = [args] {
      const NormalisedAsset n = import_normalised(args->file, args->import, false);
      if (args->roles) return print_roles(n, args->json);
      if (args->json)
        std::cout << json_text(inspect_json(n), 2) << "\n";
      else
        print_text(n);
      return 0;
    };
  });
}

}  // namespace penmime::cli
