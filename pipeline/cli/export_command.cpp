// `penmime export SET -o SET.pmpkg`: the runtime package of a motion set (DESIGN §5).

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>

#include "command.h"
#include "penmime/pipeline/file_write.h"
#include "penmime/pipeline/package_writer.h"
#include "penmime/pipeline/set_assembly.h"
#include "penmime/pipeline/set_validation.h"

namespace penmime::cli {
namespace {

// SOURCE_DATE_EPOCH (reproducible-builds.org) fixes the build time, so the
// same set exports byte-identical packages; otherwise it is now.
int64_t build_time() {
  if (const char* epoch = std::getenv("SOURCE_DATE_EPOCH")) {
    char* end = nullptr;
    const long long t = std::strtoll(epoch, &end, 10);
    if (*epoch == '\0' || *end != '\0' || t < 0)
      throw UsageError(std::string("SOURCE_DATE_EPOCH: expected seconds since 1970, found '") +
                       epoch + "'");
    return t;
  }
  return static_cast<int64_t>(std::time(nullptr));
}

// A package is made only of a set `set validate` passes: an example of two
// frames whose keyframes lie outside it assembled, exported and ran.
void refuse_invalid(MotionSetDb& set) {
  const Validation v = validate_set(set);
  if (v.ok()) return;
  const size_t n = v.problems.size();
  throw UsageError(set.path() + ": not exported: " + problem_text(v.problems.front()) +
                   (n > 1 ? " (and " + std::to_string(n - 1) + " more problems)" : "") +
                   "; `penmime set validate` lists them");
}

}  // namespace

void add_export_command(CLI::App& app, CommandBody& body) {
  struct Args {
    std::string set, output;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("export", "write the runtime package of a motion set");
  cmd->add_option("SET", a->set, "a .pmset.sqlite file")->required();
  cmd->add_option("-o,--output", a->output, "the .pmpkg file to write")
      ->required()
      ->check(kOutputPath);
  cmd->callback([a, &body] {
    body = [a] {
      check_output_path(a->output, {a->set});
      MotionSetDb set = MotionSetDb::open(a->set, false);
      refuse_invalid(set);
      const MotionSet motion_set = assemble_motion_set(set, build_time());
      save_package(motion_set, a->output);
      size_t examples = 0;
      for (const Module& m : motion_set.modules) examples += m.examples.size();
      std::printf("wrote %s: %zu modules, %zu examples, %ju bytes\n", a->output.c_str(),
                  motion_set.modules.size(), examples,
                  static_cast<uintmax_t>(std::filesystem::file_size(a->output)));
      return 0;
    };
  });
}

}  // namespace penmime::cli
