// `penmime gestures PKG [--json] [--family NAME] [--intent-filter on|off] [--seed N]
//  [--count N] [--failures DIR]`:
// the success rate of each gesture family over generated, varied pen input
// (DESIGN §10, issue 18); the failing instances written as pen traces.

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "command.h"
#include "penmime/pen_trace.h"
#include "penmime/pipeline/file_write.h"
#include "penmime/pipeline/gesture_checks.h"
#include "penmime/pipeline/import_error.h"
#include "runtime_inputs.h"

namespace penmime::cli {
namespace {

struct GesturesArgs {
  std::string package, failures;
  std::optional<std::string> family;  // every family when not given
  std::string intent_filter;          // "on" or "off" overrides the package's config
  bool json = false;
  uint64_t seed = 1;
  int count = 100;
};

nlohmann::ordered_json report_json(const std::vector<gestures::FamilyReport>& reports,
                                   const GesturesArgs& a) {
  nlohmann::ordered_json families = nlohmann::ordered_json::object();
  for (const gestures::FamilyReport& r : reports) {
    const gestures::LatencySummary l = gestures::summarise_latencies(r.latencies);
    nlohmann::ordered_json failed = nlohmann::ordered_json::array();
    for (size_t k = 0; k < r.failed.size(); ++k)
      failed.push_back({{"index", r.failed[k]}, {"why", r.failures[k]}});
    families[std::string(gestures::family_name(r.family))] = {
        {"count", r.count},
        {"passed", r.passed},
        {"success_rate", r.count ? double(r.passed) / r.count : 0.0},
        {"latency_s",
         {{"median", std::isnan(l.median) ? nullptr : nlohmann::json(l.median)},
          {"max", std::isnan(l.max) ? nullptr : nlohmann::json(l.max)}}},
        {"failed", failed}};
  }
  return {{"package", a.package}, {"seed", a.seed}, {"count", a.count}, {"families", families}};
}

void print_table(const std::vector<gestures::FamilyReport>& reports, const GesturesArgs& a) {
  std::printf("%s: %d instances per family, seed %llu\n", a.package.c_str(), a.count,
              static_cast<unsigned long long>(a.seed));
  std::printf("  %-22s %7s %8s %10s %10s  %s\n", "family", "passed", "success", "latency", "max",
              "first failure");
  for (const gestures::FamilyReport& r : reports) {
    const gestures::LatencySummary l = gestures::summarise_latencies(r.latencies);
    std::printf("  %-22s %3d/%-3d %7.1f%% ", std::string(gestures::family_name(r.family)).c_str(),
                r.passed, r.count, r.count ? 100.0 * r.passed / r.count : 0.0);
    if (std::isnan(l.median))
      std::printf("%10s %10s", "-", "-");
    else
      std::printf("%9.2fs %9.2fs", l.median, l.max);
    if (!r.failed.empty()) std::printf("  #%d: %s", r.failed.front(), r.failures.front().c_str());
    std::printf("\n");
  }
}

// The folder for the failing instances, made and checked before the
// families run: one that cannot be written says why (read-only), not after
// minutes of work.
void prepare_failures_folder(const std::string& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (!ec && !std::filesystem::is_directory(folder))
    ec = make_error_code(std::errc::not_a_directory);
  if (!ec && ::access(folder.c_str(), W_OK) != 0)
    ec = std::error_code(errno, std::generic_category());
  if (!ec) return;
  const bool read_only =
      ec == std::errc::read_only_file_system || ec == std::errc::permission_denied;
  throw UsageError("--failures: cannot make or write the folder '" + folder + "'" +
                   (read_only ? ": it is read-only (" : " (") + ec.message() + ")");
}

// Each failing instance as DIR/FAMILY-SEED-INDEX.pen.csv, to replay with `penmime run`.
void write_failures(const std::vector<gestures::FamilyReport>& reports, const GesturesArgs& a) {
  namespace fs = std::filesystem;
  for (const gestures::FamilyReport& r : reports)
    for (int index : r.failed) {
      const gestures::GestureInstance g = gestures::make_gesture(r.family, a.seed, index);
      const std::string name = std::string(gestures::family_name(r.family)) + "-" +
                               std::to_string(a.seed) + "-" + std::to_string(index) + ".pen.csv";
      write_file_atomically((fs::path(a.failures) / name).string(), format_pen_trace(g.samples));
    }
}

int run(const GesturesArgs& a) {
  std::vector<gestures::Family> families;
  if (!a.family) {
    const auto all = gestures::all_families();
    families.assign(all.begin(), all.end());
  } else if (const auto f = gestures::parse_family(*a.family)) {
    families.push_back(*f);
  } else {
    std::string known;
    for (int k = 0; k <= int(gestures::Family::unintended_walk); ++k)
      known +=
          (known.empty() ? "" : ", ") + std::string(gestures::family_name(gestures::Family(k)));
    throw UsageError("--family: unknown family '" + *a.family + "' (one of " + known + ")");
  }
  MotionSet set = load_package_input(a.package);
  if (!a.intent_filter.empty()) set.config.intent_filter = a.intent_filter == "on" ? 1 : 0;
  if (!a.failures.empty()) prepare_failures_folder(a.failures);
  std::vector<gestures::FamilyReport> reports;
  try {
    reports = gestures::run_families(set, families, a.seed, a.count);
  } catch (const std::invalid_argument& e) {
    throw ImportError(a.package + ": " + e.what());  // a set the engine refuses
  }
  if (!a.failures.empty()) write_failures(reports, a);
  if (a.json)
    std::cout << json_text(report_json(reports, a), 2) << "\n";
  else
    print_table(reports, a);
  return 0;
}

}  // namespace

void add_gestures_command(CLI::App& app, CommandBody& body) {
  auto a = std::make_shared<GesturesArgs>();
  CLI::App* cmd =
      app.add_subcommand("gestures", "success rate of each pen gesture family on generated input");
  cmd->add_option("PKG", a->package, "a .pmpkg runtime package")->required();
  cmd->add_flag("--json", a->json, "print JSON instead of a table");
  cmd->add_option("--family", a->family,
                  "run only this family (unintended_walk, the intent filter's measure, runs "
                  "only when named)");
  cmd->add_option("--intent-filter", a->intent_filter,
                  "on or off: the intent filter, instead of the package's config intent_filter")
      ->check(CLI::IsMember({"on", "off"}));
  // CLI11 reads a uint64 with strtoull, which wraps -1 and saturates past
  // 2^64; checked as a signed number (which saturates beyond this range),
  // such values are refused instead of silently changed.
  cmd->add_option("--seed", a->seed, "seed of the generated instances (0 to 4294967295)")
      ->check(CLI::Range(int64_t{0}, int64_t{std::numeric_limits<uint32_t>::max()}));
  cmd->add_option("--count", a->count, "instances per family")->check(CLI::Range(1, 100000));
  cmd->add_option("--failures", a->failures, "write the failing instances as pen traces here")
      ->check(kOutputPath);
  cmd->callback([a, &body] { body = [a] { return run(*a); }; });
}

}  // namespace penmime::cli
