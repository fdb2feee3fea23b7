#include "penmime/pipeline/recipe.h"

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "penmime/input_file.h"
#include "penmime/input_limits.h"
#include "penmime/pipeline/import_error.h"
#include "penmime/pipeline/json_input.h"
#include "penmime/pipeline/set_borrow.h"
#include "penmime/pipeline/set_output.h"
#include "penmime/pipeline/studio_set.h"

namespace penmime {
namespace {

using nlohmann::json;

// Throws for the recipe at `path`, naming the JSON element at fault.
struct RecipeReader {
  std::string path;

  // Keys and values from the file end up in the message: it stays one line.
  [[noreturn]] void fail(const std::string& where, const std::string& reason) const {
    std::string message = path + ": " + where + ": " + reason;
    std::replace_if(
        message.begin(), message.end(), [](unsigned char c) { return c < 0x20; }, '?');
    throw ImportError(message);
  }

  void only_keys(const json& object, const std::string& where,
                 std::initializer_list<const char*> keys) const {
    if (!object.is_object()) fail(where, "expected an object");
    for (const auto& item : object.items()) {
      const std::string& key = item.key();  // clang 14 lambdas cannot capture structured bindings
      if (std::none_of(keys.begin(), keys.end(), [&](const char* k) { return key == k; })) {
        std::string known;
        for (const char* k : keys) known += (known.empty() ? "" : ", ") + std::string(k);
        fail(where, "unknown key '" + key + "' (known: " + known + ")");
      }
    }
  }

  std::string text(const json& value, const std::string& where) const {
    if (!value.is_string()) fail(where, "expected a string");
    return value.get<std::string>();
  }

  double number(const json& value, const std::string& where) const {
    if (!value.is_number()) fail(where, "expected a number");
    return value.get<double>();
  }

  std::map<std::string, double> numbers(const json& object, const std::string& where) const {
    if (!object.is_object()) fail(where, "expected an object of numbers");
    std::map<std::string, double> out;
    for (const auto& [key, value] : object.items()) out[key] = number(value, where + "." + key);
    return out;
  }

  // A frame number of a range: an integer a clip can have.
  int frame(const json& value, const std::string& where) const {
    if (!value.is_number_unsigned() || value.get<uint64_t>() >= uint64_t(kMaxFrames))
      fail(where, "expected a frame number from 0 to " + std::to_string(kMaxFrames - 1) +
                      ", found " + value.dump());
    return value.get<int>();
  }

  // The path of a file inside --data: relative, without "..", so that a
  // recipe from elsewhere reads nothing outside the folder it is given.
  std::string data_file(const json& value, const std::string& where) const {
    const std::string file = text(value, where);
    const std::filesystem::path p(file);
    if (file.empty() || p.is_absolute() || p.has_root_name() || p.has_root_directory())
      fail(where, "'" + file + "' must be a path relative to --data");
    for (const std::filesystem::path& part : p)
      if (part == "..") fail(where, "'" + file + "' leaves --data ('..' is not allowed)");
    return file;
  }

  // Manual values of the module's parameters, each within bounds.
  std::map<std::string, double> parameters(const json& object, ModuleKind module,
                                           const std::string& where) const {
    const std::map<std::string, double> values = numbers(object, where);
    for (const auto& [name, value] : values) {
      const std::optional<Parameter> p = parse_parameter(name);
      const std::vector<Parameter>& allowed = module_parameters(module);
      if (!p || std::find(allowed.begin(), allowed.end(), *p) == allowed.end()) {
        std::string names;
        for (Parameter a : allowed)
          names += (names.empty() ? "" : ", ") + std::string(parameter_name(a));
        fail(where + "." + name, "no parameter of module " + std::string(module_name(module)) +
                                     " (its parameters: " + names + ")");
      }
      if (const std::string problem = parameter_value_problem(value); !problem.empty())
        fail(where + "." + name, problem + ", found " + json(value).dump());
    }
    return values;
  }

  std::map<std::string, double> config(const json& object) const {
    const std::map<std::string, double> values = numbers(object, "config");
    for (const auto& entry : values) {
      // Named copies: clang before 16 cannot capture a structured binding.
      const std::string& key = entry.first;
      const double value = entry.second;
      const bool known =
          std::any_of(std::begin(kInterfaceConfigFields), std::end(kInterfaceConfigFields),
                      [&](const InterfaceConfigField& f) { return f.name == key; });
      if (!known) fail("config." + key, "no config key");
      if (const std::string problem = config_value_problem(key, value); !problem.empty())
        fail("config." + key, problem);
    }
    return values;
  }

  Axis axis(const json& value, const std::string& where) const {
    const std::optional<Axis> a = parse_axis(text(value, where));
    if (!a) fail(where, "expected +x, -x, +y, -y, +z or -z");
    return *a;
  }

  RecipeExample example(const json& e, const std::string& where) const {
    only_keys(e, where,
              {"file", "module", "segment", "range", "clip", "name", "parameters", "units", "up",
               "forward", "root_motion"});
    RecipeExample out;
    if (!e.contains("file")) fail(where, "missing \"file\"");
    out.file = data_file(e["file"], where + ".file");
    if (!e.contains("module")) fail(where, "missing \"module\"");
    const std::string module = text(e["module"], where + ".module");
    out.add.module = parse_module(module);
    if (!out.add.module)
      fail(where + ".module", "unknown module '" + module +
                                  "' (locomotion, standing, jump, standing_jump, turn_left, "
                                  "turn_right, step_left, step_right, step_back)");
    if (e.contains("segment")) {
      const std::string segment = text(e["segment"], where + ".segment");
      if (segment == "cycle")
        out.add.cycles = CycleSplit::middle_cycle;
      else if (segment == "cycles")
        out.add.cycles = CycleSplit::every_cycle;
      else
        fail(where + ".segment", "expected \"cycle\" or \"cycles\", found '" + segment + "'");
    }
    if (e.contains("range")) {
      const json& r = e["range"];
      if (!r.is_array() || r.size() != 2)
        fail(where + ".range", "expected [first, last] frames with first < last");
      const FrameRange range{frame(r[0], where + ".range[0]"), frame(r[1], where + ".range[1]")};
      if (range.last <= range.first)
        fail(where + ".range", "expected [first, last] frames with first < last");
      if (out.add.cycles != CycleSplit::none) fail(where, "give either \"range\" or \"segment\"");
      out.add.range = range;
    }
    if (e.contains("root_motion")) {
      const std::string mode = text(e["root_motion"], where + ".root_motion");
      const std::optional<RootMotionMode> m = parse_root_motion(mode);
      if (!m)
        fail(where + ".root_motion",
             "expected \"auto\", \"keep\" or \"from-feet\", found '" + mode + "'");
      out.add.root_motion = *m;
    }
    if (e.contains("clip")) out.add.clip = text(e["clip"], where + ".clip");
    if (e.contains("name")) out.add.name = text(e["name"], where + ".name");
    if (e.contains("parameters"))
      out.parameters = parameters(e["parameters"], *out.add.module, where + ".parameters");
    if (e.contains("units")) {
      out.add.world.metres_per_unit = number(e["units"], where + ".units");
      if (const std::string problem = metres_per_unit_problem(*out.add.world.metres_per_unit);
          !problem.empty())
        fail(where + ".units", problem);
    }
    if (e.contains("up")) out.add.world.up = axis(e["up"], where + ".up");
    if (e.contains("forward")) out.add.world.forward = axis(e["forward"], where + ".forward");
    return out;
  }

  RecipeBorrow borrow(const json& b, const std::string& where) const {
    only_keys(b, where, {"from", "module", "map"});
    RecipeBorrow out;
    if (!b.contains("from")) fail(where, "missing \"from\"");
    out.from = text(b["from"], where + ".from");
    if (!b.contains("module")) fail(where, "missing \"module\"");
    const std::string module = text(b["module"], where + ".module");
    const std::optional<ModuleKind> m = parse_module(module);
    if (!m) fail(where + ".module", "unknown module '" + module + "'");
    out.module = *m;
    if (b.contains("map")) {
      if (!b["map"].is_object())
        fail(where + ".map", "expected {\"source\": {...}, \"target\": {...}}");
      out.map = b["map"].dump();
    }
    return out;
  }
};

// `file` must be a regular file inside `data_dir` once links are followed: a
// link inside --data that points elsewhere is refused like "../".
void check_data_file(const std::string& data_dir, const std::string& file) {
  namespace fs = std::filesystem;
  const fs::path path = fs::path(data_dir) / file;
  if (!fs::is_regular_file(path))
    throw SetEditError(path.string() +
                       ": no such file (the recipe's files are relative to --data)");
  std::error_code ec;
  const fs::path folder = fs::canonical(data_dir, ec), target = fs::canonical(path, ec);
  const auto [end, rest] =
      std::mismatch(folder.begin(), folder.end(), target.begin(), target.end());
  if (ec || end != folder.end())
    throw SetEditError(path.string() + ": leads outside --data " + data_dir + " (through a link)");
}

// The recipe's borrowed modules; the studio set, when one comes from it, is
// built once beside the set being built, in the temporary folder that goes
// with the build (set_output.h).
void borrow_modules(MotionSetDb& set, const Recipe& recipe, const std::string& data_dir,
                    const std::string& temp) {
  namespace fs = std::filesystem;
  const std::string studio = temp + "-studio.pmset.sqlite";
  for (size_t i = 0; i < recipe.borrows.size(); ++i) {
    const RecipeBorrow& b = recipe.borrows[i];
    std::string from = (fs::path(data_dir) / b.from).string();
    if (b.from != "studio") check_data_file(data_dir, b.from);
    if (b.from == "studio") {
      if (!fs::exists(studio)) build_studio_set(studio);
      from = studio;
    }
    const MapOverride map =
        b.map.empty() ? MapOverride{}
                      : parse_map_override(b.map, "borrow[" + std::to_string(i) + "].map");
    borrow_module(set, from, b.module, map, b.from == "studio" ? "studio (built in)" : b.from);
  }
}

}  // namespace

Recipe read_recipe(const std::string& path) {
  return parse_recipe(without_bom(read_import_file(path)), path);
}

Recipe parse_recipe(std::string_view text, const std::string& path) {
  json root = parse_json_input(text, path);
  const RecipeReader reader{path};
  reader.only_keys(root, "recipe", {"name", "config", "examples", "borrow"});
  Recipe recipe;
  recipe.name = root.contains("name") ? reader.text(root["name"], "name")
                                      : std::filesystem::path(path).stem().string();
  if (root.contains("config")) recipe.config = reader.config(root["config"]);
  if (!root.contains("examples") || !root["examples"].is_array() || root["examples"].empty())
    reader.fail("examples", "expected a non-empty array of examples");
  for (size_t i = 0; i < root["examples"].size(); ++i)
    recipe.examples.push_back(
        reader.example(root["examples"][i], "examples[" + std::to_string(i) + "]"));
  if (root.contains("borrow")) {
    if (!root["borrow"].is_array()) reader.fail("borrow", "expected an array");
    for (size_t i = 0; i < root["borrow"].size(); ++i)
      recipe.borrows.push_back(
          reader.borrow(root["borrow"][i], "borrow[" + std::to_string(i) + "]"));
  }
  return recipe;
}

std::vector<std::string> build_set(const Recipe& recipe, const std::string& data_dir,
                                   const std::string& output, bool replace,
                                   const Progress& progress) {
  namespace fs = std::filesystem;
  if (fs::exists(output) && !replace)
    throw SetEditError(output + ": already exists (give --force to replace it)");
  for (const RecipeExample& e : recipe.examples) check_data_file(data_dir, e.file);
  std::vector<std::string> warnings;
  write_set_atomically(output, replace, [&](const std::string& temp) {
    MotionSetDb set = MotionSetDb::create(temp, recipe.name);
    for (size_t i = 0; i < recipe.examples.size(); ++i) {
      const RecipeExample& e = recipe.examples[i];
      if (progress) progress(i, recipe.examples.size(), e.file);
      AddRequest add = e.add;
      add.files = {(fs::path(data_dir) / e.file).string()};
      const AddReport report = add_to_set(set, add);
      for (const std::string& w : report.warnings) warnings.push_back(e.file + ": " + w);
      for (const std::string& example : report.examples_added)
        for (const auto& [name, value] : e.parameters)
          set_manual_parameter(set, example, name, value);
    }
    for (const auto& [key, value] : recipe.config) set_config_value(set, key, value);
    borrow_modules(set, recipe, data_dir, temp);
    if (progress) progress(recipe.examples.size(), recipe.examples.size(), "");
  });
  return warnings;
}

}  // namespace penmime
