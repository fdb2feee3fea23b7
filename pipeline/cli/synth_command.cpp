// `penmime synth -o DIR`: writes the studio set's example clips as BVH
// (centimetres, +Y up, facing +Z, 60 fps), one file per example, for
// motionsets/studio/recipe.json to build the default motion set from.

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "command.h"
#include "penmime/pipeline/bvh.h"
#include "penmime/pipeline/studio_motions.h"

namespace penmime::cli {

void add_synth_command(CLI::App& app, CommandBody& body) {
  struct Args {
    std::string output;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("synth", "write the studio set's example clips as BVH");
  cmd->add_option("-o,--output", a->output, "the folder to write the .bvh files to")->required();
  cmd->add_flag("--json", a->json, "list the examples as JSON");
  cmd->callback([a, &body] {
    body = [a] {
      namespace fs = std::filesystem;
      fs::create_directories(a->output);
      nlohmann::ordered_json listing = nlohmann::ordered_json::array();
      const std::vector<studio::StudioExample> examples = studio::studio_examples();
      for (const studio::StudioExample& e : examples) {
        const std::string file = e.name + ".bvh";
        write_bvh(e.clip, (fs::path(a->output) / file).string());
        nlohmann::ordered_json intended = nlohmann::ordered_json::object();
        for (const auto& [parameter, value] : e.intended)
          intended[parameter_name(parameter)] = value;
        listing.push_back({{"file", file},
                           {"module", module_name(e.module)},
                           {"frames", e.clip.frame_count},
                           {"intended", intended}});
      }
      if (a->json) {
        std::printf("%s\n", listing.dump(2).c_str());
      } else {
        for (const auto& e : listing)
          std::printf("%-26s %-14s %4d frames  %s\n", e["file"].get<std::string>().c_str(),
                      e["module"].get<std::string>().c_str(), e["frames"].get<int>(),
                      e["intended"].dump().c_str());
        std::printf("wrote %zu clips to %s\n", examples.size(), a->output.c_str());
      }
      return 0;
    };
  });
}

}  // namespace penmime::cli
