// `penmime build RECIPE --data DIR -o SET.pmset.sqlite`: a whole motion set from a recipe.

#include <cstdio>
#include <filesystem>

#include "command.h"
#include "penmime/pipeline/file_write.h"
#include "penmime/pipeline/recipe.h"
#include "progress_bar.h"

namespace penmime::cli {

void add_build_command(CLI::App& app, CommandBody& body) {
  struct Args {
    std::string recipe, data, output;
    bool force = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("build", "build a motion set from a recipe (JSON)");
  cmd->add_option("RECIPE", a->recipe, "the recipe .json")->required();
  cmd->add_option("--data", a->data, "the folder the recipe's files are relative to")->required();
  cmd->add_option("-o,--output", a->output, "the .pmset.sqlite to write")
      ->required()
      ->check(kOutputPath);
  cmd->add_flag("--force", a->force, "replace an existing output");
  cmd->callback([a, &body] {
    body = [a] {
      const Recipe recipe = read_recipe(a->recipe);
      std::vector<std::string> inputs = {a->recipe};
      for (const RecipeExample& e : recipe.examples)
        inputs.push_back((std::filesystem::path(a->data) / e.file).string());
      for (const RecipeBorrow& b : recipe.borrows)
        inputs.push_back((std::filesystem::path(a->data) / b.from).string());
      check_output_path(a->output, inputs);
      const std::vector<std::string> warnings =
          build_set(recipe, a->data, a->output, a->force, terminal_progress("building"));
      for (const std::string& w : warnings) std::printf("warning: %s\n", w.c_str());
      std::printf("built %s ('%s') from %zu recipe entries\n", a->output.c_str(),
                  recipe.name.c_str(), recipe.examples.size());
      return 0;
    };
  });
}

}  // namespace penmime::cli
