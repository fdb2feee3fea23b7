#pragma once
// The pieces every `penmime` subcommand shares: how it reports failure and
// how it reads a motion file into the DESIGN §2 world frame.

#include <CLI/CLI.hpp>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>

#include "penmime/pipeline/asset.h"
#include "penmime/pipeline/world_frame.h"

namespace penmime::cli {

// Bad usage or bad input: exit code 2 (DESIGN §8).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The check of every option that names a file to write: an empty name is
// refused with the option's name, before anything runs.
inline const CLI::Validator kOutputPath(
    [](const std::string& path) { return path.empty() ? std::string("an empty path") : ""; },
    "PATH");

// CLI::Range for a number that must also be finite (CLI::Range lets NaN through).
inline CLI::Validator finite_range(double low, double high) {
  return CLI::Validator(
      [=](const std::string& text) {
        double v = 0;
        if (CLI::detail::lexical_cast(text, v) && std::isfinite(v) && v >= low && v <= high)
          return std::string();
        return "expected a number from " + CLI::detail::to_string(low) + " to " +
               CLI::detail::to_string(high) + ", found '" + text + "'";
      },
      "NUMBER");
}

// `j` as text; a name that is not UTF-8 (a file's name, say) is shown with
// U+FFFD where its bad bytes were, instead of failing the command.
template <typename Json>
std::string json_text(const Json& j, int indent = -1) {
  return j.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

// --units / --up / --forward, shared by every command that imports a file.
struct ImportOptions {
  std::optional<double> units;
  std::optional<std::string> up, forward;

  void add_to(CLI::App& command);
  WorldFrameOptions world_frame_options() const;
};

struct NormalisedAsset {
  Asset asset;
  WorldFrame frame;
};

// Imports `path`; unless `raw`, converts it to metres, +Y up, facing +Z.
NormalisedAsset import_normalised(const std::string& path, const ImportOptions& options, bool raw);

// A subcommand's body runs inside this: it returns the exit code.
using CommandBody = std::function<int()>;

void add_inspect_command(CLI::App& app, CommandBody& body);
void add_fk_command(CLI::App& app, CommandBody& body);
void add_set_command(CLI::App& app, CommandBody& body);
void add_export_command(CLI::App& app, CommandBody& body);
void add_build_command(CLI::App& app, CommandBody& body);
void add_run_command(CLI::App& app, CommandBody& body);
void add_synth_command(CLI::App& app, CommandBody& body);
void add_tablet_command(CLI::App& app, CommandBody& body);
void add_metrics_command(CLI::App& app, CommandBody& body);
void add_retarget_command(CLI::App& app, CommandBody& body);
void add_gestures_command(CLI::App& app, CommandBody& body);

}  // namespace penmime::cli
