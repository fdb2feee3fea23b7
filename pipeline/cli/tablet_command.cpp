// `penmime tablet list | record | decode`: live pen tablets (DESIGN §7
// "Devices", §8). `decode` is the tool for a tablet that does not work: it
// shows where penmime looks for the pen in a report descriptor and what a
// given report decodes to.

#include "command.h"

#ifdef PENMIME_HAS_TABLET

#include <cctype>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <thread>

#include "penmime/input_file.h"
#include "penmime/pen_trace.h"
#include "penmime/pipeline/file_write.h"
#include "penmime/tablet/tablet_stream.h"

namespace penmime::cli {
namespace {

using nlohmann::ordered_json;
using namespace penmime::tablet;

std::string hex(uint32_t value) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%X", value);
  return text;
}

// "cm", "inch", "degrees", "radians" for a unit of length or angle, else "none"
// or the raw code.
std::string unit_name(uint32_t unit) {
  if (unit == 0) return "none";
  static const char* kLengthNames[] = {"", "cm", "radians", "inch", "degrees"};
  if ((unit >> 4) == 1 && (unit & 0xF) >= 1 && (unit & 0xF) <= 4) return kLengthNames[unit & 0xF];
  return hex(unit);
}

const char* physical_unit(PenRole role) {
  switch (role) {
    case PenRole::x:
    case PenRole::y:
      return "mm";
    case PenRole::tilt_x:
    case PenRole::tilt_y:
    case PenRole::twist:
      return "degrees";
    case PenRole::pressure:
      return "0..1";
    default:
      return "on/off";
  }
}

ordered_json field_json(const PenField& f) {
  ordered_json j;
  j["name"] = pen_role_name(f.role);
  j["usage_page"] = hid_usage_page(f.usage);
  j["usage"] = hid_usage_id(f.usage);
  j["report_id"] = f.report_id;
  j["bit_offset"] = f.bit_offset;
  j["bit_size"] = f.bit_size;
  j["logical_min"] = f.logical_min;
  j["logical_max"] = f.logical_max;
  j["physical_min"] = f.physical_min;
  j["physical_max"] = f.physical_max;
  j["unit"] = unit_name(f.unit);
  j["unit_exponent"] = f.unit_exponent;
  if (!is_pen_switch(f.role)) {
    j["scale"] = f.scale;  // physical units per count
    j["physical_unit"] = physical_unit(f.role);
  }
  if (!f.fallback.empty()) j["fallback"] = f.fallback;
  return j;
}

// What a user asks first: area, pressure levels, tilt, buttons.
ordered_json capabilities_json(const PenLayout& l) {
  auto extent = [&](PenRole r) {
    const PenField& f = *l.field(r);
    return f.physical(f.logical_max) - f.physical(f.logical_min);
  };
  ordered_json j;
  j["report_id"] = l.report_id;
  j["report_bytes"] = l.report_bytes;
  j["width_mm"] = extent(PenRole::x);
  j["height_mm"] = extent(PenRole::y);
  int64_t pressure_levels = 0;
  if (const std::optional<PenField>& p = l.field(PenRole::pressure))
    pressure_levels = p->logical_max - p->logical_min + 1;
  j["pressure_levels"] = pressure_levels;
  j["tilt"] = l.has(PenRole::tilt_x) && l.has(PenRole::tilt_y);
  j["twist"] = l.has(PenRole::twist);
  ordered_json switches = ordered_json::array();
  for (const std::optional<PenField>& f : l.fields)
    if (f && is_pen_switch(f->role)) switches.push_back(pen_role_name(f->role));
  j["switches"] = switches;
  return j;
}

void print_capabilities(const PenLayout& l) {
  const ordered_json c = capabilities_json(l);
  std::printf(
      "  pen report %d (%u bytes): %.1f x %.1f mm, %lld pressure levels, tilt %s, twist %s\n",
      l.report_id, l.report_bytes, c["width_mm"].get<double>(), c["height_mm"].get<double>(),
      c["pressure_levels"].get<long long>(), c["tilt"].get<bool>() ? "yes" : "no",
      c["twist"].get<bool>() ? "yes" : "no");
  std::string switches;
  for (const auto& s : c["switches"]) switches += " " + s.get<std::string>();
  std::printf("  switches:%s\n", switches.empty() ? " none" : switches.c_str());
  for (const std::optional<PenField>& f : l.fields)
    if (f && !f->fallback.empty())
      std::printf("  %s: %s\n", pen_role_name(f->role), f->fallback.c_str());
}

// ---- list ------------------------------------------------------------------

// Empty when `t` can be opened, else why not (usually permissions).
std::string open_problem(HidLayer& hid, const TabletInfo& t) {
  try {
    hid.open(t.device);
    return "";
  } catch (const TabletError& e) {
    return e.what();
  }
}

int run_list(bool json) {
  const std::unique_ptr<HidLayer> hid = make_hidapi_layer();
  int without_pen = 0;
  const std::vector<TabletInfo> tablets = survey_tablets(*hid, &without_pen);
  ordered_json all = ordered_json::array();
  int usable = 0;
  for (const TabletInfo& t : tablets) {
    ordered_json j;
    j["name"] = t.device.display_name();
    j["path"] = t.device.path;
    j["vendor_id"] = t.device.vendor_id;
    j["product_id"] = t.device.product_id;
    std::string problem = t.problem;
    if (problem.empty()) problem = open_problem(*hid, t);
    j["usable"] = problem.empty();
    if (!problem.empty()) j["problem"] = problem;
    ordered_json pens = ordered_json::array();
    for (const PenLayout& l : t.pen.layouts) pens.push_back(capabilities_json(l));
    j["pens"] = pens;
    usable += problem.empty();
    all.push_back(j);
    if (json) continue;
    std::printf("%s\n", j["name"].get<std::string>().c_str());
    for (const PenLayout& l : t.pen.layouts) print_capabilities(l);
    if (!problem.empty()) std::printf("  not usable: %s\n", problem.c_str());
  }
  const std::string summary =
      std::to_string(without_pen) + " other HID interface(s) without a pen collection";
  if (json) {
    std::cout << json_text(ordered_json{{"tablets", all}, {"interfaces_without_pen", without_pen}},
                           2)
              << "\n";
  } else if (tablets.empty()) {
    std::printf("no tablet found (%s)\n", summary.c_str());
  } else {
    std::printf("%d usable tablet(s); %s\n", usable, summary.c_str());
  }
  return 0;
}

// ---- record ----------------------------------------------------------------

volatile std::sig_atomic_t g_interrupted = 0;

struct RecordArgs {
  std::string output;
  double seconds = 0;  // 0: until Ctrl-C
  size_t device = 0;
};

// Samples of tablet 0 until the time is up, Ctrl-C, or the tablet stops.
std::vector<PenSample> record_samples(TabletStream& stream, double seconds) {
  std::vector<PenSample> samples;
  g_interrupted = 0;
  auto previous = std::signal(SIGINT, [](int) { g_interrupted = 1; });
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  PenSample s;
  while (!g_interrupted && stream.running(0) && (seconds == 0 || elapsed() < seconds)) {
    while (stream.pop(0, s)) samples.push_back(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  stream.stop();
  while (stream.pop(0, s)) samples.push_back(s);
  std::signal(SIGINT, previous);
  // Traces start at 0: the first sample's time.
  const double t0 = samples.empty() ? 0 : samples.front().t;
  for (PenSample& p : samples) p.t -= t0;
  return samples;
}

int run_record(const RecordArgs& a) {
  const std::unique_ptr<HidLayer> hid = make_hidapi_layer();
  std::vector<TabletInfo> tablets = survey_tablets(*hid);
  const std::vector<TabletInfo> usable = usable_tablets(tablets);
  if (usable.empty()) {
    const std::string why = tablets.empty() ? "" : ": " + tablets.front().problem;
    throw std::runtime_error("no usable tablet found" + why + " (see penmime tablet list)");
  }
  if (a.device >= usable.size())
    throw UsageError("--device " + std::to_string(a.device) + ": there are " +
                     std::to_string(usable.size()) + " usable tablet(s)");
  check_output_path(a.output, {});
  TabletStream stream(*hid, {usable[a.device]});
  std::fprintf(stderr, "recording %s; press Ctrl-C to stop\n",
               usable[a.device].device.display_name().c_str());
  const std::vector<PenSample> samples = record_samples(stream, a.seconds);
  const std::string failure = stream.status(0) == "stopped" ? "" : stream.status(0);
  write_file_atomically(a.output, format_pen_trace(samples));
  std::printf("wrote %s: %zu samples, %.3f s\n", a.output.c_str(), samples.size(),
              samples.empty() ? 0.0 : samples.back().t);
  if (stream.dropped_samples(0) > 0)
    std::fprintf(stderr, "penmime: %zu samples dropped (reader queue full)\n",
                 stream.dropped_samples(0));
  if (!failure.empty()) throw TabletError(failure);
  return 0;
}

// ---- decode ----------------------------------------------------------------

std::vector<uint8_t> read_descriptor_file(const std::string& path) {
  std::string bytes;
  if (const std::string reason = read_input_file(path, bytes); !reason.empty())
    throw UsageError(path + ": " + reason);
  return {bytes.begin(), bytes.end()};
}

// "10 01 c0 57 00", "1001c05700" or "10:01:c0": hex digits, separators ignored.
std::vector<uint8_t> parse_hex(const std::string& text) {
  std::vector<uint8_t> out;
  std::string digits;
  for (char c : text) {
    if (std::isxdigit(static_cast<unsigned char>(c)))
      digits += c;
    else if (c != ' ' && c != ':' && c != ',' && c != '-')
      throw UsageError(std::string("--report: '") + c + "' is not a hex digit");
  }
  if (digits.size() % 2) throw UsageError("--report: odd number of hex digits");
  for (size_t k = 0; k < digits.size(); k += 2)
    out.push_back(uint8_t(std::stoi(digits.substr(k, 2), nullptr, 16)));
  return out;
}

void print_layout(const PenLayout& l) {
  std::printf("pen report %d: %u bytes\n", l.report_id, l.report_bytes);
  std::printf("  %-9s %-14s %-9s %-24s %-24s %s\n", "name", "usage", "bits", "logical", "physical",
              "unit");
  for (const std::optional<PenField>& f : l.fields) {
    if (!f) continue;
    const std::string usage = hex(hid_usage_page(f->usage)) + ":" + hex(hid_usage_id(f->usage));
    const std::string bits = std::to_string(f->bit_offset) + "+" + std::to_string(f->bit_size);
    const std::string logical =
        std::to_string(f->logical_min) + ".." + std::to_string(f->logical_max);
    const std::string physical =
        std::to_string(f->physical_min) + ".." + std::to_string(f->physical_max);
    std::string unit = unit_name(f->unit);
    if (f->unit_exponent) unit += " e" + std::to_string(f->unit_exponent);
    std::printf("  %-9s %-14s %-9s %-24s %-24s %s", pen_role_name(f->role), usage.c_str(),
                bits.c_str(), logical.c_str(), physical.c_str(), unit.c_str());
    if (f->role == PenRole::pressure)
      std::printf("  -> 0..1 over the logical range");
    else if (!is_pen_switch(f->role))
      std::printf("  -> %.6g %s/count", f->scale, physical_unit(f->role));
    if (!f->fallback.empty()) std::printf("  (%s)", f->fallback.c_str());
    std::printf("\n");
  }
}

ordered_json state_json(const PenState& s) {
  ordered_json values;
  for (int r = 0; r < kPenRoleCount; ++r)
    if (s.present[r]) {
      if (is_pen_switch(PenRole(r)))
        values[pen_role_name(PenRole(r))] = s.value[r] != 0;
      else
        values[pen_role_name(PenRole(r))] = s.value[r];
    }
  const PenSample p = to_pen_sample(s, 0);
  return {{"report_id", s.report_id},
          {"values", values},
          {"sample",
           {{"x", p.x},
            {"y", p.y},
            {"pressure", p.pressure},
            {"tilt_x", p.tilt_x},
            {"tilt_y", p.tilt_y},
            {"buttons", p.buttons},
            {"in_range", p.in_range}}}};
}

// " (pen reports: 2, 16)", the IDs a --report could have.
std::string pen_report_ids(const PenDecoder& pen) {
  std::string ids;
  for (const PenLayout& l : pen.layouts)
    ids += (ids.empty() ? "" : ", ") + std::to_string(l.report_id);
  return " (pen reports: " + ids + ")";
}

struct DecodeArgs {
  std::string descriptor, report;
  bool json = false;
};

int run_decode(const DecodeArgs& a) {
  const std::vector<uint8_t> bytes = read_descriptor_file(a.descriptor);
  HidDescriptor descriptor;
  try {
    descriptor = parse_hid_descriptor(bytes);
  } catch (const HidDescriptorError& e) {
    throw UsageError(a.descriptor + ": " + e.what());
  }
  const PenDecoder pen = build_pen_decoder(descriptor);
  ordered_json j;
  j["file"] = a.descriptor;
  j["bytes"] = bytes.size();
  j["uses_report_ids"] = descriptor.uses_report_ids;
  ordered_json pens = ordered_json::array();
  for (const PenLayout& l : pen.layouts) {
    ordered_json fields = ordered_json::array();
    for (const std::optional<PenField>& f : l.fields)
      if (f) fields.push_back(field_json(*f));
    pens.push_back({{"report_id", l.report_id},
                    {"report_bytes", l.report_bytes},
                    {"capabilities", capabilities_json(l)},
                    {"fields", fields}});
  }
  j["pens"] = pens;
  if (!a.json) {
    std::printf("%s: %zu bytes, %zu fields, %s\n", a.descriptor.c_str(), bytes.size(),
                descriptor.fields.size(),
                descriptor.uses_report_ids ? "with report IDs" : "without report IDs");
    for (const PenLayout& l : pen.layouts) {
      print_capabilities(l);
      print_layout(l);
    }
  }
  int exit_code = 0;
  std::string problem;
  // A descriptor without a pen, or a report that is none, is bad input (exit 2).
  if (!pen.has_pen()) {
    problem = a.descriptor + ": no pen: no X and Y in a Digitizer Pen or Stylus collection";
    exit_code = 2;
  } else if (!a.report.empty()) {
    PenState state;
    std::string reason;
    const std::vector<uint8_t> report = parse_hex(a.report);
    switch (decode_pen_report(pen, report, state, &reason)) {
      case ReportStatus::pen:
        // The decoder ignores trailing bytes (hidapi pads reports to the longest
        // on some systems); a report typed here is the one report it names.
        for (const PenLayout& l : pen.layouts)
          if (l.report_id == state.report_id && report.size() > l.report_bytes)
            throw UsageError("--report: report " + std::to_string(l.report_id) + ": " +
                             std::to_string(report.size()) + " bytes, expected " +
                             std::to_string(l.report_bytes));
        j["report"] = state_json(state);
        break;
      case ReportStatus::other:
        problem = "--report: report " + std::to_string(report[0]) + " is not a pen report" +
                  pen_report_ids(pen);
        exit_code = 2;
        break;
      case ReportStatus::malformed:
        throw UsageError("--report: " + reason);
    }
  }
  if (!problem.empty()) j["problem"] = problem;
  if (a.json) {
    std::cout << json_text(j, 2) << "\n";
  } else if (j.contains("report")) {
    std::printf("report:\n");
    for (const auto& [name, value] : j["report"]["values"].items())
      std::printf("  %-9s %s\n", name.c_str(), json_text(value).c_str());
    std::printf("pen sample: %s\n", json_text(j["report"]["sample"]).c_str());
  }
  if (!problem.empty()) std::cerr << "penmime: " << problem << "\n";
  return exit_code;
}

}  // namespace

void add_tablet_command(CLI::App& app, CommandBody& body) {
  CLI::App* tablet = app.add_subcommand("tablet", "live pen tablets (hidapi)");
  tablet->require_subcommand(1);

  auto json = std::make_shared<bool>(false);
  CLI::App* list = tablet->add_subcommand("list", "tablets, their pens, or why none is usable");
  list->add_flag("--json", *json, "print JSON");
  list->callback([json, &body] { body = [json] { return run_list(*json); }; });

  auto record = std::make_shared<RecordArgs>();
  CLI::App* rec = tablet->add_subcommand("record", "write a pen trace (DESIGN §2) from a tablet");
  rec->add_option("-o,--output", record->output, "the .pen.csv file to write")
      ->required()
      ->check(kOutputPath);
  rec->add_option("--seconds", record->seconds, "stop after this long (default: at Ctrl-C)")
      ->check(CLI::Validator(
          [](const std::string& text) {  // CLI::PositiveNumber lets NaN through
            double v = 0;
            if (CLI::detail::lexical_cast(text, v) && std::isfinite(v) && v > 0)
              return std::string();
            return "expected a number of seconds above 0, found '" + text + "'";
          },
          "SECONDS"));
  rec->add_option("--device", record->device, "which usable tablet, as `tablet list` orders them");
  rec->callback([record, &body] { body = [record] { return run_record(*record); }; });

  auto decode = std::make_shared<DecodeArgs>();
  CLI::App* dec = tablet->add_subcommand("decode", "the pen layout of a report descriptor");
  dec->add_option("DESCRIPTOR", decode->descriptor, "a raw report descriptor (.rdesc)")->required();
  dec->add_option("--report", decode->report, "a report in hex, report-ID byte first");
  dec->add_flag("--json", decode->json, "print JSON");
  dec->callback([decode, &body] { body = [decode] { return run_decode(*decode); }; });
}

}  // namespace penmime::cli

#else  // built with PENMIME_TABLET=OFF

#include <iostream>

namespace penmime::cli {

void add_tablet_command(CLI::App& app, CommandBody& body) {
  CLI::App* tablet = app.add_subcommand("tablet", "live pen tablets (not in this build)");
  tablet->allow_extras();
  tablet->callback([&body] {
    body = [] {
      std::cerr << "penmime: built without tablet support (configure with -DPENMIME_TABLET=ON)\n";
      return 1;
    };
  });
}

}  // namespace penmime::cli

#endif
