// `penmime synth -o DIR`: writes the studio set's example clips as BVH
// (centimetres, +Y up, facing +Z, 60 fps), one file per example, for
// motionsets/studio/recipe.json to build the default motion set from.

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "command.h"
#include "penmime/pipeline/bvh.h"
#include "penmime/pipeline/file_write.h"
#include "penmime/pipeline/studio_motions.h"

namespace penmime::cli {
namespace {

// Writes the clips into a new folder beside `folder` and then moves them in,
// so a failure (a full disk) leaves nothing partial: no half-written folder,
// and in an existing one each file old or new.
void write_clips_whole(const std::vector<std::pair<std::string, const Clip*>>& files,
                       const std::string& folder) {
  namespace fs = std::filesystem;
  fs::path target = fs::absolute(folder).lexically_normal();
  // "out/" names the folder out: its temporary goes beside it, not inside.
  if (!target.has_filename()) target = target.parent_path();
  try {
    fs::create_directories(target.parent_path());
    Temporary temp(target.string(), Temporary::Kind::folder);
    for (const auto& [file, clip] : files) try {
        write_bvh(*clip, temp.path() + "/" + file);
      } catch (const FileWriteError& e) {
        throw FileWriteError(naming_output(e.what(), temp.path(), target.string()));
      }
    if (!fs::exists(target)) {
      fs::rename(temp.path(), target);
      temp.moved_into_place();
      return;
    }
    // A rename fails on a folder of a clip's name: found before the first
    // one, so that the folder gets every clip or none.
    for (const auto& [file, clip] : files)
      if (fs::is_directory(fs::symlink_status(target / file)))
        throw FileWriteError(folder + ": cannot write the clips: " + file +
                             " there is a folder (nothing was written)");
    for (const auto& [file, clip] : files) fs::rename(temp.path() + "/" + file, target / file);
  } catch (const fs::filesystem_error& e) {
    throw FileWriteError(folder + ": cannot write the clips: " + e.code().message());
  }
}

}  // namespace

void add_synth_command(CLI::App& app, CommandBody& body) {
  struct Args {
    std::string output;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("synth", "write the studio set's example clips as BVH");
  cmd->add_option("-o,--output", a->output, "the folder to write the .bvh files to")
      ->required()
      ->check(kOutputPath);
  cmd->add_flag("--json", a->json, "list the examples as JSON");
  cmd->callback([a, &body] {
    body = [a] {
      namespace fs = std::filesystem;
      if (fs::exists(a->output) && !fs::is_directory(a->output))
        throw UsageError("-o: " + a->output + " is not a folder");
      nlohmann::ordered_json listing = nlohmann::ordered_json::array();
      const std::vector<studio::StudioExample> examples = studio::studio_examples();
      std::vector<std::pair<std::string, const Clip*>> files;
      for (const studio::StudioExample& e : examples) {
        const std::string file = e.name + ".bvh";
        files.emplace_back(file, &e.clip);
        nlohmann::ordered_json intended = nlohmann::ordered_json::object();
        for (const auto& [parameter, value] : e.intended)
          intended[parameter_name(parameter)] = value;
        listing.push_back({{"file", file},
                           {"module", module_name(e.module)},
                           {"frames", e.clip.frame_count},
                           {"intended", intended}});
      }
      write_clips_whole(files, a->output);
      if (a->json) {
        std::printf("%s\n", json_text(listing, 2).c_str());
      } else {
        for (const auto& e : listing)
          std::printf("%-26s %-14s %4d frames  %s\n", e["file"].get<std::string>().c_str(),
                      e["module"].get<std::string>().c_str(), e["frames"].get<int>(),
                      json_text(e["intended"]).c_str());
        std::printf("wrote %zu clips to %s\n", examples.size(), a->output.c_str());
      }
      return 0;
    };
  });
}

}  // namespace penmime::cli
