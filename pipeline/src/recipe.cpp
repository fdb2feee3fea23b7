#include "penmime/pipeline/recipe.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "penmime/pipeline/import_error.h"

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
    out.file = text(e["file"], where + ".file");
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
      if (!r.is_array() || r.size() != 2 || !r[0].is_number_unsigned() ||
          !r[1].is_number_unsigned() || r[1].get<int>() <= r[0].get<int>())
        fail(where + ".range", "expected [first, last] frames with first < last");
      if (out.add.cycles != CycleSplit::none) fail(where, "give either \"range\" or \"segment\"");
      out.add.range = FrameRange{r[0].get<int>(), r[1].get<int>()};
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
    if (e.contains("parameters")) out.parameters = numbers(e["parameters"], where + ".parameters");
    if (e.contains("units")) {
      out.add.world.metres_per_unit = number(e["units"], where + ".units");
      if (!(*out.add.world.metres_per_unit > 0)) fail(where + ".units", "must be positive");
    }
    if (e.contains("up")) out.add.world.up = axis(e["up"], where + ".up");
    if (e.contains("forward")) out.add.world.forward = axis(e["forward"], where + ".forward");
    return out;
  }
};

// "path:line: reason" from nlohmann's parse error, whose byte offset locates it.
[[noreturn]] void throw_syntax_error(const std::string& path, std::string_view text,
                                     const json::parse_error& e) {
  const size_t end = std::min<size_t>(e.byte, text.size());
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + end, '\n'));
  std::string reason = e.what();
  const size_t colon = reason.find(": ", reason.find("parse error"));
  if (colon != std::string::npos) reason = reason.substr(colon + 2);
  throw_import_error(path, line, reason);
}

}  // namespace

Recipe read_recipe(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ImportError(path + ": cannot open the recipe");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_recipe(buffer.str(), path);
}

Recipe parse_recipe(std::string_view text, const std::string& path) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    throw_syntax_error(path, text, e);
  } catch (const json::exception& e) {  // a number beyond double range: out_of_range 406
    const std::string what = e.what();
    throw ImportError(path + ": " + what.substr(what.find("] ") + 2));
  }
  const RecipeReader reader{path};
  reader.only_keys(root, "recipe", {"name", "config", "examples"});
  Recipe recipe;
  recipe.name = root.contains("name") ? reader.text(root["name"], "name")
                                      : std::filesystem::path(path).stem().string();
  if (root.contains("config")) recipe.config = reader.numbers(root["config"], "config");
  if (!root.contains("examples") || !root["examples"].is_array() || root["examples"].empty())
    reader.fail("examples", "expected a non-empty array of examples");
  for (size_t i = 0; i < root["examples"].size(); ++i)
    recipe.examples.push_back(
        reader.example(root["examples"][i], "examples[" + std::to_string(i) + "]"));
  return recipe;
}

std::vector<std::string> build_set(const Recipe& recipe, const std::string& data_dir,
                                   const std::string& output, bool replace,
                                   const Progress& progress) {
  namespace fs = std::filesystem;
  if (fs::exists(output) && !replace)
    throw SetEditError(output + ": already exists (give --force to replace it)");
  for (const RecipeExample& e : recipe.examples)
    if (!fs::is_regular_file(fs::path(data_dir) / e.file))
      throw SetEditError((fs::path(data_dir) / e.file).string() +
                         ": no such file (the recipe's files are relative to --data)");
  std::vector<std::string> warnings;
  const std::string temp = output + ".tmp-build";
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(temp + suffix);
  try {
    {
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
      if (progress) progress(recipe.examples.size(), recipe.examples.size(), "");
    }
    // The old set's WAL must not outlive it: it would be replayed into the new file.
    for (const char* suffix : {"-wal", "-shm"}) fs::remove(output + suffix);
    fs::rename(temp, output);
  } catch (...) {
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(temp + suffix);
    throw;
  }
  return warnings;
}

}  // namespace penmime
