// `penmime set new|add|mark|analyze|validate|info|param|config|borrow|unborrow|undo|redo|
// history`: motion-set database work (DESIGN §4, §8). Each editing subcommand is one edit
// of the set, one step of its history.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "command.h"
#include "penmime/pipeline/error_line.h"
#include "penmime/pipeline/set_borrow.h"
#include "penmime/pipeline/set_edits.h"
#include "penmime/pipeline/set_history.h"
#include "penmime/pipeline/set_output.h"
#include "penmime/pipeline/set_validation.h"
#include "progress_bar.h"

namespace penmime::cli {
namespace {

ModuleKind module_option(const std::string& name) {
  const std::optional<ModuleKind> m = parse_module(name);
  if (!m)
    throw UsageError("--module: unknown module '" + name +
                     "' (locomotion, standing, jump, standing_jump, turn_left, turn_right, "
                     "step_left, step_right, step_back)");
  return *m;
}

// "left_down:12,right_up:20.5" as keyframes.
std::vector<ClipKeyframe> keyframes_option(const std::string& text) {
  std::vector<ClipKeyframe> out;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    const size_t colon = item.find(':');
    const std::optional<KeyframeKind> kind = parse_keyframe(item.substr(0, colon));
    char* end = nullptr;
    const double frame =
        colon == std::string::npos ? NAN : std::strtod(item.c_str() + colon + 1, &end);
    if (!kind || std::isnan(frame) || *end != '\0')
      throw UsageError("--keyframes: '" + item +
                       "' is not KIND:FRAME (kinds: left_down, left_up, right_down, right_up, "
                       "takeoff, landing)");
    out.push_back({frame, *kind});
    start = comma + 1;
  }
  return out;
}

void print_list(const char* label, const std::vector<std::string>& items) {
  if (items.empty()) return;
  std::printf("%s (%zu):", label, items.size());
  for (const std::string& i : items) std::printf(" %s", i.c_str());
  std::printf("\n");
}

void print_warnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
}

std::string keyframe_sequence_text(const std::vector<KeyframeKind>& sequence) {
  std::string s;
  for (KeyframeKind k : sequence) s += (s.empty() ? "" : " ") + std::string(keyframe_name(k));
  return s.empty() ? "(none)" : s;
}

nlohmann::ordered_json validation_json(const Validation& v) {
  nlohmann::ordered_json problems = nlohmann::ordered_json::array();
  for (const SetProblem& p : v.problems)
    problems.push_back({{"example", p.example},
                        {"frame", p.frame >= 0 ? nlohmann::ordered_json(p.frame) : nullptr},
                        {"message", p.message}});
  nlohmann::ordered_json loo = nlohmann::ordered_json::object();
  for (const ModuleCheck& m : v.modules) {
    nlohmann::ordered_json errors = nlohmann::ordered_json::object();
    for (const auto& [example, error] : m.leave_one_out)
      errors[example] = std::isfinite(error) ? nlohmann::ordered_json(error) : nullptr;
    loo[std::string(module_name(m.module))] = errors;
  }
  return {{"ok", v.ok()}, {"problems", problems}, {"leave_one_out_m", loo}};
}

// The modules the set has no examples for: the figure never enters them
// (the engine ignores a request for a module its set lacks).
std::vector<std::string> missing_modules(const Validation& v) {
  std::vector<std::string> out;
  for (int k = 0; k < kModuleKindCount; ++k) {
    const auto kind = static_cast<ModuleKind>(k);
    if (std::none_of(v.modules.begin(), v.modules.end(),
                     [&](const ModuleCheck& m) { return m.module == kind; }))
      out.emplace_back(module_name(kind));
  }
  return out;
}

nlohmann::ordered_json info_json(MotionSetDb& set, const Validation& v) {
  nlohmann::ordered_json j;
  j["name"] = set.name();
  j["file"] = set.path();
  j["joints"] = set.skeleton().joint_count();
  nlohmann::ordered_json clips = nlohmann::ordered_json::array();
  for (const ClipRecord& c : set.clips()) {
    nlohmann::ordered_json contacts = nlohmann::ordered_json::array();
    for (const FootContact& f : set.contacts(c.id))
      contacts.push_back({f.foot == Foot::left ? "left" : "right", f.first_frame, f.last_frame});
    clips.push_back({{"id", c.id},
                     {"name", c.name},
                     {"source", c.source_path},
                     {"frames", c.frame_count},
                     {"fps", 1.0 / c.frame_time},
                     {"contacts", contacts}});
  }
  j["clips"] = clips;
  nlohmann::ordered_json modules = nlohmann::ordered_json::array();
  const std::vector<ExampleRecord> examples = set.examples();
  const std::vector<BorrowedClip> borrowed = borrowed_clips(set);
  for (const ModuleCheck& m : v.modules) {
    nlohmann::ordered_json module;
    module["module"] = module_name(m.module);
    nlohmann::ordered_json names = nlohmann::ordered_json::array();
    for (Parameter p : module_parameters(m.module)) names.push_back(parameter_name(p));
    module["parameters"] = names;
    nlohmann::ordered_json sequence = nlohmann::ordered_json::array();
    for (KeyframeKind k : m.sequence) sequence.push_back(keyframe_name(k));
    module["keyframe_sequence"] = sequence;
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const ExampleRecord& e : examples) {
      if (e.module != m.module) continue;
      nlohmann::ordered_json keys = nlohmann::ordered_json::array();
      for (const ClipKeyframe& k : set.keyframes(e.id))
        keys.push_back({keyframe_name(k.kind), k.frame});
      nlohmann::ordered_json params = nlohmann::ordered_json::object();
      for (const ParameterRecord& p : set.parameters(e.id))
        params[std::string(parameter_name(p.name))] = {
            {"value", p.value}, {"source", p.manual ? "manual" : "computed"}};
      nlohmann::ordered_json from;  // null for the set's own examples
      for (const BorrowedClip& b : borrowed)
        if (b.clip_id == e.clip_id)
          from = {{"set", b.source_set},
                  {"name", b.source_name},
                  {"clip", b.source_clip},
                  {"leg_ratio", b.leg_ratio}};
      list.push_back({{"name", e.name},
                      {"clip_id", e.clip_id},
                      {"frames", {e.first_frame, e.last_frame}},
                      {"keyframes", keys},
                      {"parameters", params},
                      {"borrowed_from", from}});
    }
    module["examples"] = list;
    modules.push_back(module);
  }
  j["modules"] = modules;
  j["missing_modules"] = missing_modules(v);
  nlohmann::ordered_json config = nlohmann::ordered_json::object();
  const InterfaceConfig c = set.config();
  for (const InterfaceConfigField& f : kInterfaceConfigFields)
    config[std::string(f.name)] = c.*f.member;
  j["config"] = config;
  nlohmann::ordered_json warnings = nlohmann::ordered_json::array();
  for (const SetProblem& p : v.problems) warnings.push_back(problem_text(p));
  j["warnings"] = warnings;
  return j;
}

void print_info(MotionSetDb& set, const Validation& v) {
  std::printf("%s: motion set '%s', %d joints, %zu clips, %zu modules\n", set.path().c_str(),
              set.name().c_str(), set.skeleton().joint_count(), set.clips().size(),
              v.modules.size());
  const std::vector<ExampleRecord> examples = set.examples();
  const std::vector<BorrowedClip> borrowed = borrowed_clips(set);
  for (const ModuleCheck& m : v.modules) {
    std::printf("module %s\n  keyframe sequence: %s\n", std::string(module_name(m.module)).c_str(),
                keyframe_sequence_text(m.sequence).c_str());
    for (const ExampleRecord& e : examples) {
      if (e.module != m.module) continue;
      std::printf("  %-32s frames %d:%d ", e.name.c_str(), e.first_frame, e.last_frame);
      for (const ParameterRecord& p : set.parameters(e.id))
        std::printf(" %s=%.3f%s", std::string(parameter_name(p.name)).c_str(), p.value,
                    p.manual ? "(manual)" : "");
      for (const BorrowedClip& b : borrowed)
        if (b.clip_id == e.clip_id)
          std::printf("  borrowed from '%s' (%s, clip %s, leg ratio %.3f)", b.source_name.c_str(),
                      b.source_set.c_str(), b.source_clip.c_str(), b.leg_ratio);
      std::printf("\n");
    }
  }
  std::string missing;
  for (const std::string& m : missing_modules(v)) missing += (missing.empty() ? "" : ", ") + m;
  if (!missing.empty())
    std::printf(
        "no examples for: %s (the figure does not enter these modules; a pen gesture "
        "for one leaves it in its current module)\n",
        missing.c_str());
  for (const SetProblem& p : v.problems) std::printf("warning: %s\n", problem_text(p).c_str());
}

struct SetArgs {
  std::string set, name, clip, module, range, cycles, example, keyframes, parameter, key, from, map,
      root_motion;
  std::vector<std::string> files;
  double value = NAN;
  bool auto_mark = false, json = false, clear = false;
  ImportOptions import;
};

void add_new(CLI::App& set_cmd, CommandBody& body) {
  auto a = std::make_shared<SetArgs>();
  CLI::App* cmd = set_cmd.add_subcommand("new", "create an empty motion set");
  cmd->add_option("SET", a->set, "the new .pmset.sqlite file")->required()->check(kOutputPath);
  cmd->add_option("--name", a->name, "the set's name")->required();
  cmd->callback([a, &body] {
    body = [a] {
      write_set_atomically(a->set, false,
                           [&](const std::string& temp) { MotionSetDb::create(temp, a->name); });
      std::printf("created %s ('%s')\n", a->set.c_str(), a->name.c_str());
      return 0;
    };
  });
}

void add_add(CLI::App& set_cmd, CommandBody& body) {
  auto a = std::make_shared<SetArgs>();
  CLI::App* cmd = set_cmd.add_subcommand("add", "import clips, and make examples of a module");
  cmd->add_option("SET", a->set)->required();
  cmd->add_option("FILE", a->files, ".bvh, .gltf or .glb files")->required();
  cmd->add_option("--clip", a->clip, "only this clip of each file");
  cmd->add_option("--module", a->module, "make examples of this module");
  cmd->add_option("--range", a->range, "example frames FIRST:LAST (inclusive; default all)");
  cmd->add_option("--cycles", a->cycles, "examples of one gait cycle: every | middle")
      ->check(CLI::IsMember({"every", "middle"}));
  cmd->add_option("--name", a->name, "the example's name (default: from the clip)");
  cmd->add_option("--root-motion", a->root_motion,
                  "auto (default: travel from the planted feet for an in-place clip of a "
                  "travelling module, with a warning) | keep | from-feet")
      ->check(CLI::IsMember({"auto", "keep", "from-feet"}));
  a->import.add_to(*cmd);
  cmd->callback([a, &body] {
    body = [a] {
      AddRequest r;
      r.files = a->files;
      r.world = a->import.world_frame_options();
      if (!a->clip.empty()) r.clip = a->clip;
      if (!a->module.empty()) r.module = module_option(a->module);
      if (!a->range.empty()) r.range = parse_frame_range(a->range);
      if (!a->cycles.empty())
        r.cycles = a->cycles == "every" ? CycleSplit::every_cycle : CycleSplit::middle_cycle;
      if (!a->name.empty()) r.name = a->name;
      if (!a->root_motion.empty()) r.root_motion = *parse_root_motion(a->root_motion);
      MotionSetDb set = MotionSetDb::open(a->set, true);
      const AddReport report = add_to_set(set, r, terminal_progress("importing"));
      print_list("added clips", report.clips_added);
      for (const std::string& c : report.clips_present)
        std::printf("clip %s is already in the set (no change)\n", c.c_str());
      print_list("added examples", report.examples_added);
      if (!report.mesh_added.empty())
        std::printf("added the skinned mesh of %s\n", report.mesh_added.c_str());
      print_warnings(report.warnings);
      return 0;
    };
  });
}

void add_mark(CLI::App& set_cmd, CommandBody& body) {
  auto a = std::make_shared<SetArgs>();
  CLI::App* cmd = set_cmd.add_subcommand("mark", "set keyframes: --auto from contacts, or by hand");
  cmd->add_option("SET", a->set)->required();
  cmd->add_flag("--auto", a->auto_mark, "propose keyframes from the foot contacts");
  cmd->add_option("--example", a->example, "only this example");
  cmd->add_option("--keyframes", a->keyframes, "KIND:FRAME,... (clip frames) for --example");
  cmd->callback([a, &body] {
    body = [a] {
      if (a->auto_mark == !a->keyframes.empty())
        throw UsageError("set mark: give either --auto or --example E --keyframes KIND:FRAME,...");
      MotionSetDb set = MotionSetDb::open(a->set, true);
      if (a->auto_mark) {
        const std::optional<std::string> only =
            a->example.empty() ? std::nullopt : std::optional(a->example);
        print_list("marked", mark_keyframes_from_contacts(set, only));
        return 0;
      }
      if (a->example.empty()) throw UsageError("set mark: --keyframes needs --example");
      set_keyframes(set, a->example, keyframes_option(a->keyframes));
      std::printf("set the keyframes of %s\n", a->example.c_str());
      return 0;
    };
  });
}

void add_analyze(CLI::App& set_cmd, CommandBody& body) {
  auto a = std::make_shared<SetArgs>();
  CLI::App* cmd = set_cmd.add_subcommand("analyze", "contacts, keyframes and parameters");
  cmd->add_option("SET", a->set)->required();
  cmd->callback([a, &body] {
    body = [a] {
      MotionSetDb set = MotionSetDb::open(a->set, true);
      const AnalyzeReport r = analyze_set(set, terminal_progress("analysing"));
      std::printf("analysed %d clips and %d examples; proposed keyframes for %d\n", r.clips,
                  r.examples, r.examples_marked);
      print_warnings(r.warnings);
      return 0;
    };
  });
}

void add_validate(CLI::App& set_cmd, CommandBody& body) {
  auto a = std::make_shared<SetArgs>();
  CLI::App* cmd = set_cmd.add_subcommand("validate", "every problem; exit 1 when there is one");
  cmd->add_option("SET", a->set)->required();
  cmd->add_flag("--json", a->json, "print JSON");
  cmd->callback([a, &body] {
    body = [a] {
      MotionSetDb set = MotionSetDb::open(a->set, false);
      const Validation v = validate_set(set);
      if (a->json) {
        std::cout << json_text(validation_json(v), 2) << "\n";
      } else {
        for (const SetProblem& p : v.problems) std::printf("%s\n", problem_text(p).c_str());
        for (const ModuleCheck& m : v.modules)
          for (const auto& [example, error] : m.leave_one_out)
            if (std::isfinite(error))
              std::printf("%s: leave-one-out error %.1f cm\n", example.c_str(), 100 * error);
        std::printf("%s: %s\n", a->set.c_str(),
                    v.ok() ? "valid" : (std::to_string(v.problems.size()) + " problems").c_str());
      }
      return v.ok() ? 0 : 1;
    };
  });
}

void add_info(CLI::App& set_cmd, CommandBody& body) {
  auto a = std::make_shared<SetArgs>();
  CLI::App* cmd =
      set_cmd.add_subcommand("info", "modules, examples, parameters, sequences, warnings");
  cmd->add_option("SET", a->set)->required();
  cmd->add_flag("--json", a->json, "print JSON");
  cmd->callback([a, &body] {
    body = [a] {
      MotionSetDb set = MotionSetDb::open(a->set, false);
      const Validation v = validate_set(set);
      if (a->json)
        std::cout << json_text(info_json(set, v), 2) << "\n";
      else
        print_info(set, v);
      return 0;
    };
  });
}

void add_param(CLI::App& set_cmd, CommandBody& body) {
  auto a = std::make_shared<SetArgs>();
  CLI::App* cmd =
      set_cmd.add_subcommand("param", "set an example's parameter by hand (or --clear)");
  cmd->add_option("SET", a->set)->required();
  cmd->add_option("EXAMPLE", a->example)->required();
  cmd->add_option("NAME", a->parameter, "speed, angle, tilt, bend_stretch, duck or height")
      ->required();
  cmd->add_option("VALUE", a->value, "the manual value");
  cmd->add_flag("--clear", a->clear, "forget the manual value; analysis computes it again");
  cmd->callback([a, &body] {
    body = [a] {
      if (a->clear == !std::isnan(a->value)) throw UsageError("set param: give a VALUE or --clear");
      MotionSetDb set = MotionSetDb::open(a->set, true);
      if (a->clear)
        clear_manual_parameter(set, a->example, a->parameter);
      else
        set_manual_parameter(set, a->example, a->parameter, a->value);
      return 0;
    };
  });
}

void add_config(CLI::App& set_cmd, CommandBody& body) {
  auto a = std::make_shared<SetArgs>();
  CLI::App* cmd = set_cmd.add_subcommand("config", "set a pen-interface gain or threshold");
  cmd->add_option("SET", a->set)->required();
  cmd->add_option("KEY", a->key)->required();
  cmd->add_option("VALUE", a->value)->required();
  cmd->callback([a, &body] {
    body = [a] {
      MotionSetDb set = MotionSetDb::open(a->set, true);
      set_config_value(set, a->key, a->value);
      return 0;
    };
  });
}

void add_borrow(CLI::App& set_cmd, CommandBody& body) {
  auto a = std::make_shared<SetArgs>();
  CLI::App* cmd = set_cmd.add_subcommand(
      "borrow", "add another set's examples of a module, retargeted onto this set's skeleton");
  cmd->add_option("SET", a->set)->required();
  cmd->add_option("--from", a->from, "the .pmset.sqlite file to borrow from")->required();
  cmd->add_option("--module", a->module, "the module to borrow")->required();
  cmd->add_option("--map", a->map, "joint-map override: {\"source\": {...}, \"target\": {...}}");
  cmd->callback([a, &body] {
    body = [a] {
      const ModuleKind module = module_option(a->module);
      const MapOverride map = a->map.empty() ? MapOverride{} : read_map_override(a->map);
      MotionSetDb set = MotionSetDb::open(a->set, true);
      const BorrowReport r = borrow_module(set, a->from, module, map);
      print_list("borrowed examples", r.examples_added);
      if (!r.examples_present.empty())
        print_list("already borrowed (no change)", r.examples_present);
      std::printf("module %s from %s, leg ratio %.3f\n", a->module.c_str(), a->from.c_str(),
                  r.leg_ratio);
      print_warnings(r.warnings);
      return 0;
    };
  });
}

void add_unborrow(CLI::App& set_cmd, CommandBody& body) {
  auto a = std::make_shared<SetArgs>();
  CLI::App* cmd = set_cmd.add_subcommand("unborrow", "remove borrowed examples (of one module)");
  cmd->add_option("SET", a->set)->required();
  cmd->add_option("--module", a->module, "only this module's (default: every borrowed example)");
  cmd->callback([a, &body] {
    body = [a] {
      const std::optional<ModuleKind> module =
          a->module.empty() ? std::nullopt : std::optional(module_option(a->module));
      MotionSetDb set = MotionSetDb::open(a->set, true);
      const std::vector<std::string> removed = unborrow(set, module);
      if (removed.empty()) std::printf("no borrowed examples (no change)\n");
      print_list("removed", removed);
      return 0;
    };
  });
}

// `set undo` and `set redo`: the last step of the set's history (an edit of
// `penmime set`'s or the editor's) taken back, or made again.
void add_replay(CLI::App& set_cmd, CommandBody& body, bool undo) {
  auto a = std::make_shared<SetArgs>();
  CLI::App* cmd =
      set_cmd.add_subcommand(undo ? "undo" : "redo", undo ? "take back the set's last edit"
                                                          : "make the last undone edit again");
  cmd->add_option("SET", a->set)->required();
  cmd->callback([a, &body, undo] {
    body = [a, undo] {
      MotionSetDb set = MotionSetDb::open(a->set, true);
      const std::optional<ReplayedStep> step = undo ? undo_edit(set) : redo_edit(set);
      if (!step)
        std::printf("nothing to %s (no change)\n", undo ? "undo" : "redo");
      else
        std::printf("%s %s\n", undo ? "undid" : "redid", step->step.name.c_str());
      return 0;
    };
  });
}

void add_history(CLI::App& set_cmd, CommandBody& body) {
  auto a = std::make_shared<SetArgs>();
  CLI::App* cmd = set_cmd.add_subcommand("history", "list the set's edits, oldest first");
  cmd->add_option("SET", a->set)->required();
  cmd->add_flag("--json", a->json, "JSON output");
  cmd->callback([a, &body] {
    body = [a] {
      MotionSetDb set = MotionSetDb::open(a->set, false);
      const std::vector<HistoryStep> steps = history(set);
      if (a->json) {
        nlohmann::json out = nlohmann::json::array();
        for (const HistoryStep& s : steps)
          out.push_back({{"id", s.id}, {"name", s.name}, {"undone", s.undone}});
        std::cout << json_text(out, 2) << "\n";
        return 0;
      }
      for (const HistoryStep& s : steps)
        std::printf("%6lld  %s%s\n", static_cast<long long>(s.id), escaped_controls(s.name).c_str(),
                    s.undone ? "  (undone)" : "");
      return 0;
    };
  });
}

}  // namespace

void add_set_command(CLI::App& app, CommandBody& body) {
  CLI::App* set_cmd = app.add_subcommand("set", "motion-set database work");
  set_cmd->require_subcommand(1);
  add_new(*set_cmd, body);
  add_add(*set_cmd, body);
  add_mark(*set_cmd, body);
  add_analyze(*set_cmd, body);
  add_validate(*set_cmd, body);
  add_info(*set_cmd, body);
  add_param(*set_cmd, body);
  add_config(*set_cmd, body);
  add_borrow(*set_cmd, body);
  add_unborrow(*set_cmd, body);
  add_replay(*set_cmd, body, true);
  add_replay(*set_cmd, body, false);
  add_history(*set_cmd, body);
}

}  // namespace penmime::cli
