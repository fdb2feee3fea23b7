#pragma once
// The pieces every `penmime` subcommand shares: how it reports failure and
// how it reads a motion file into the DESIGN §2 world frame.

#include <CLI/CLI.hpp>
#include <functional>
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
