// The motion-set database through the `penmime set`, `build` and `export`
// commands a user runs: a real set built from Bandai mocap, what analysis puts
// in it, the package it exports, and what bad requests leave behind (nothing).

#include <gmock/gmock.h>
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "penmime/package.h"
#include "penmime/pipeline/example_checks.h"
#include "penmime/pipeline/import.h"
#include "penmime/pipeline/import_error.h"
#include "penmime/pipeline/motion_set_db.h"
#include "penmime/pipeline/recipe.h"
#include "penmime/pipeline/skinned_mesh.h"
#include "penmime/pipeline/world_frame.h"
#include "test_support.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string in_quotes(const std::string& s) {
  return "'" + s + "'";
}
std::string in_quotes(const char* s) {
  return in_quotes(std::string(s));
}

std::string bandai(const std::string& name) {
  return test::shared_data("mocap/bandai-1/dataset-1_" + name + "_001.bvh");
}

// Each test works in a folder of its own.
class MotionSetCommands : public ::testing::Test {
 protected:
  void SetUp() override {
    if (test::shared_data("mocap/bandai-1").empty())
      GTEST_SKIP() << "shared test data not found: " PENMIME_SHARED_DATA "/mocap/bandai-1";
    dir_ = test::fresh_test_dir("set");
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  test::CommandResult run(const std::string& args) { return test::run_penmime(args); }

  // A set with one walk cycle as a locomotion example.
  std::string walk_set() {
    const std::string set = path("walk.pmset.sqlite");
    EXPECT_EQ(run("set new " + in_quotes(set) + " --name walk").exit_code, 0);
    const auto r = run("set add " + in_quotes(set) + " " + in_quotes(bandai("walk_feminine")) +
                       " --module locomotion --cycles middle --name walk");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return set;
  }

  std::string build_recipe(const std::string& output) {
    const auto r = run("build " + in_quotes(PENMIME_RECIPES "/bandai_feminine.json") + " --data " +
                       in_quotes(PENMIME_SHARED_DATA "/mocap") + " -o " + in_quotes(output));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return output;
  }

  json info(const std::string& set) {
    const auto r = run("set info --json " + in_quotes(set));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return json::parse(r.out);
  }

  fs::path dir_;
};

const json& example_named(const json& info, const std::string& name) {
  for (const json& m : info["modules"])
    for (const json& e : m["examples"])
      if (e["name"] == name) return e;
  throw std::runtime_error("no example " + name);
}

double parameter(const json& info, const std::string& example, const std::string& name) {
  return example_named(info, example)["parameters"][name]["value"].get<double>();
}

TEST_F(MotionSetCommands, BandaiRecipeBuildsAValidSetWithOrderedSpeedsAndStepAngles) {
  const std::string set = build_recipe(path("bandai.pmset.sqlite"));
  const auto validate = run("set validate " + in_quotes(set));
  EXPECT_EQ(validate.exit_code, 0) << validate.out;
  const json j = info(set);
  EXPECT_LT(parameter(j, "walk", "speed"), parameter(j, "run", "speed"));
  EXPECT_LT(parameter(j, "run", "speed"), parameter(j, "dash", "speed"));
  // walk-back keeps facing forward while it moves backwards. (walk-left and
  // walk-right are turned walks in this data, the pelvis turned toward the
  // travel: validation rejects them as side steps, see below.)
  EXPECT_NEAR(parameter(j, "step_back", "angle"), 180.0, 25.0);  // in [0, 360)
  // Contacts of every walking clip alternate: sorted by start, the feet take turns.
  for (const json& clip : j["clips"]) {
    SCOPED_TRACE(clip["name"].get<std::string>());
    const json& contacts = clip["contacts"];
    ASSERT_GE(contacts.size(), 4u);
    for (size_t k = 1; k < contacts.size(); ++k) EXPECT_NE(contacts[k][0], contacts[k - 1][0]);
  }
  // Every example of a module has the module's sequence, which is not empty.
  for (const json& m : j["modules"]) {
    EXPECT_FALSE(m["keyframe_sequence"].empty()) << m["module"];
    for (const json& e : m["examples"]) {
      std::vector<std::string> kinds;
      for (const json& k : e["keyframes"]) kinds.push_back(k[0]);
      EXPECT_EQ(json(kinds), m["keyframe_sequence"]) << e["name"];
    }
  }
  EXPECT_TRUE(j["warnings"].empty()) << j["warnings"];
}

// Validation looks at what each example does and says what is wrong, where,
// by how much and what to do: a turned walk is no side step, the first
// frames of a walk are no standing example.
TEST_F(MotionSetCommands, ValidateRejectsExamplesThatDoNotDoWhatTheirModuleDoes) {
  const std::string set = path("bad.pmset.sqlite");
  ASSERT_EQ(run("set new " + in_quotes(set) + " --name bad").exit_code, 0);
  const std::string walk = bandai("walk_feminine"), left = bandai("walk-left_feminine");
  if (walk.empty() || left.empty()) GTEST_SKIP() << "shared test data not found";
  for (const std::string& add :
       {in_quotes(walk) + " --module locomotion --cycles middle --name walk",
        in_quotes(walk) + " --module standing --range 40:60 --name stand",
        in_quotes(left) + " --module step_left --cycles middle --name left"}) {
    const auto r = run("set add " + in_quotes(set) + " " + add);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const auto v = run("set validate " + in_quotes(set));
  EXPECT_EQ(v.exit_code, 1) << v.out;
  EXPECT_NE(v.out.find("stand: frame 40: standing example, frames 40-60: moves at "),
            std::string::npos)
      << v.out;
  EXPECT_NE(v.out.find("a standing example moves at most 0.15"), std::string::npos) << v.out;
  EXPECT_NE(v.out.find("left: frame"), std::string::npos) << v.out;
  EXPECT_NE(v.out.find("off the module's 90 (at most 45 off)"), std::string::npos) << v.out;
  EXPECT_EQ(v.out.find("walk: frame"), std::string::npos) << "the walk itself is fine: " << v.out;
}

TEST(ExampleChecks, TooManyExamplesSayHowManyAndWhatToDo) {
  EXPECT_TRUE(check_example_count(ModuleKind::locomotion, 128).empty());
  const std::vector<SetProblem> p = check_example_count(ModuleKind::locomotion, 580);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].message.find("580 examples"), std::string::npos) << p[0].message;
  EXPECT_NE(p[0].message.find("at most 128"), std::string::npos) << p[0].message;
  EXPECT_NE(p[0].message.find("--cycles middle"), std::string::npos) << p[0].message;
  EXPECT_EQ(p[0].message.find("fit_blend_basis"), std::string::npos) << p[0].message;
}

TEST_F(MotionSetCommands, ExportedPackageHoldsWhatTheDatabaseHolds) {
  const std::string set = build_recipe(path("bandai.pmset.sqlite"));
  const std::string package = path("bandai.pmpkg");
  const auto r = run("export " + in_quotes(set) + " -o " + in_quotes(package));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const PackageLoadResult loaded = load_package_file(package);
  ASSERT_TRUE(loaded) << loaded.error;
  const MotionSet& m = *loaded.set;
  const json j = info(set);
  EXPECT_EQ(m.provenance.set_name, "bandai-feminine");
  EXPECT_EQ(m.skeleton.joint_count(), j["joints"].get<int>());
  size_t examples = 0;
  for (const json& module : j["modules"]) {
    const Module* loaded_module = m.find(*parse_module(module["module"].get<std::string>()));
    ASSERT_NE(loaded_module, nullptr) << module["module"];
    ASSERT_EQ(loaded_module->examples.size(), module["examples"].size());
    for (size_t i = 0; i < loaded_module->examples.size(); ++i) {
      const Example& e = loaded_module->examples[i];
      const json& stored = module["examples"][i];
      SCOPED_TRACE(e.name);
      EXPECT_EQ(e.name, stored["name"]);
      EXPECT_EQ(e.motion.frame_count,
                stored["frames"][1].get<int>() - stored["frames"][0].get<int>() + 1);
      ASSERT_EQ(e.keyframes.size(), stored["keyframes"].size());
      for (size_t k = 0; k < e.keyframes.size(); ++k) {
        EXPECT_EQ(keyframe_name(e.keyframes[k].kind), stored["keyframes"][k][0].get<std::string>());
        const double frames =
            stored["keyframes"][k][1].get<double>() - stored["frames"][0].get<int>();
        EXPECT_NEAR(e.keyframes[k].time, frames * e.motion.frame_time, 1e-5);
      }
      for (size_t p = 0; p < loaded_module->parameters.size(); ++p)
        EXPECT_NEAR(
            e.parameters[p],
            stored["parameters"][std::string(parameter_name(loaded_module->parameters[p]))]["value"]
                .get<double>(),
            1e-5);
      ++examples;
    }
  }
  EXPECT_EQ(examples, 4u);
  EXPECT_NEAR(m.config.speed_gain, j["config"]["speed_gain"].get<double>(), 1e-7);
}

// Reproducible builds: SOURCE_DATE_EPOCH fixes the one time in a package.
TEST_F(MotionSetCommands, SameRecipeGivesByteIdenticalPackages) {
  setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
  std::string packages[2];
  for (int i = 0; i < 2; ++i) {
    const std::string set = build_recipe(path("set" + std::to_string(i) + ".pmset.sqlite"));
    packages[i] = path("set" + std::to_string(i) + ".pmpkg");
    const auto r = run("export " + in_quotes(set) + " -o " + in_quotes(packages[i]));
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
  unsetenv("SOURCE_DATE_EPOCH");
  EXPECT_FALSE(test::file_contents(packages[0]).empty());
  EXPECT_EQ(test::file_contents(packages[0]), test::file_contents(packages[1]));
  EXPECT_EQ(load_package_file(packages[0]).set->provenance.build_time, 1700000000);
}

// `set undo` and `set redo` go along the set's history, whatever made it;
// `set history` lists it.
TEST_F(MotionSetCommands, UndoAndRedoGoAlongTheHistory) {
  const std::string set = walk_set();
  const json added = info(set);
  ASSERT_EQ(run("set param " + in_quotes(set) + " walk speed 1.7").exit_code, 0);
  const json edited = info(set);
  auto r = run("set history --json " + in_quotes(set));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json steps = json::parse(r.out);
  ASSERT_EQ(steps.size(), 2u) << r.out;  // the add, then the parameter ("set new" is no edit)
  EXPECT_EQ(steps[1]["name"], "speed of walk");
  EXPECT_FALSE(steps[1]["undone"].get<bool>());
  r = run("set undo " + in_quotes(set));
  EXPECT_EQ(r.out, "undid speed of walk\n") << r.err;
  EXPECT_EQ(info(set), added);
  r = run("set redo " + in_quotes(set));
  EXPECT_EQ(r.out, "redid speed of walk\n") << r.err;
  EXPECT_EQ(info(set), edited);
  EXPECT_EQ(run("set undo " + in_quotes(set)).exit_code, 0);
  EXPECT_EQ(run("set undo " + in_quotes(set)).exit_code, 0);  // the add: no clip left
  EXPECT_EQ(info(set)["clips"].size(), 0u);
  const std::string before = test::file_contents(set);
  r = run("set undo " + in_quotes(set));
  EXPECT_EQ(r.out, "nothing to undo (no change)\n");
  EXPECT_EQ(test::file_contents(set), before);
  r = run("set history " + in_quotes(set));
  EXPECT_NE(r.out.find("speed of walk  (undone)"), std::string::npos) << r.out;
}

TEST_F(MotionSetCommands, ReAddingTheSameFileChangesNothingAndSaysSo) {
  const std::string set = walk_set();
  const std::string before = test::file_contents(set);
  const auto r = run("set add " + in_quotes(set) + " " + in_quotes(bandai("walk_feminine")));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::HasSubstr("already in the set (no change)"));
  EXPECT_EQ(info(set)["clips"].size(), 1u);
  EXPECT_EQ(test::file_contents(set), before);
}

TEST_F(MotionSetCommands, AnotherSkeletonIsRefusedNamingTheFirstDifferingJoint) {
  const std::string set = walk_set();
  const std::string cmu = test::shared_data("mocap/cmu/131_02.bvh");
  if (cmu.empty()) GTEST_SKIP() << "no CMU data";
  const std::string before = test::file_contents(set);
  const auto r = run("set add " + in_quotes(set) + " " + in_quotes(cmu));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err,
            "penmime: " + cmu +
                ": clip '131_02' has another skeleton than the set: joint 0 is 'Hips', the set's "
                "is 'joint_Root'\n");
  EXPECT_EQ(test::file_contents(set), before);
}

// Each bad request gives one line, exit code 2, and leaves the file as it was.
TEST_F(MotionSetCommands, BadRequestsChangeNothing) {
  const std::string set = walk_set();
  const std::string walk = in_quotes(bandai("walk_feminine"));
  const std::string before = test::file_contents(set);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"set add " + in_quotes(set) + " " + in_quotes(path("missing.bvh")),
       path("missing.bvh") + ": no such file"},
      {"set add " + in_quotes(set) + " " + walk + " --module walking",
       "penmime: --module: unknown module 'walking' (locomotion, standing, jump, standing_jump, "
       "turn_left, turn_right, step_left, step_right, step_back)"},
      {"set add " + in_quotes(set) + " " + walk + " --module locomotion --range 100:150",
       "penmime: frames 100:150 of clip 'dataset-1_walk_feminine_001' overlap example 'walk' of "
       "module locomotion"},
      {"set add " + in_quotes(set) + " " + walk + " --module locomotion --range 50:20",
       "penmime: range '50:20': expected FIRST:LAST frames with FIRST < LAST"},
      {"set param " + in_quotes(set) + " walk speed fast",
       "penmime: Could not convert: VALUE = fast (see penmime --help)"},
      {"set param " + in_quotes(set) + " walk height 1",
       "penmime: 'height' is no parameter of module locomotion (its parameters: speed, angle, "
       "tilt, "
       "bend_stretch, duck)"},
      {"set param " + in_quotes(set) + " nobody speed 1",
       "penmime: no example named 'nobody' in " + set},
      {"set config " + in_quotes(set) + " speed_gian 1",
       "penmime: 'speed_gian' is no config key (keys: filter_alpha, responsive_alpha, speed_gain, "
       "move_threshold, jump_threshold, jump_gain, duck_gain, tilt_gain, turn_angle_threshold, "
       "turn_gain, jump_max_press, turn_flick_distance, turn_flick_window, intent_filter)"},
      {"set config " + in_quotes(set) + " intent_filter 0.5",
       "penmime: config intent_filter: 0.5 is neither 0 (off) nor 1 (on)"},
      {"set mark " + in_quotes(set) + " --example walk --keyframes right_down:1,left_down:x",
       "penmime: --keyframes: 'left_down:x' is not KIND:FRAME (kinds: left_down, left_up, "
       "right_down, right_up, takeoff, landing)"},
  };
  for (const auto& [args, line] : cases) {
    SCOPED_TRACE(args);
    const auto r = run(args);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err, line + "\n");
    EXPECT_EQ(test::file_contents(set), before);
  }
}

TEST_F(MotionSetCommands, ManualParameterWinsOverAnalysisUntilCleared) {
  const std::string set = walk_set();
  const double computed = parameter(info(set), "walk", "speed");
  ASSERT_EQ(run("set param " + in_quotes(set) + " walk speed 1.5").exit_code, 0);
  ASSERT_EQ(run("set analyze " + in_quotes(set)).exit_code, 0);
  json j = info(set);
  EXPECT_EQ(parameter(j, "walk", "speed"), 1.5);
  EXPECT_EQ(example_named(j, "walk")["parameters"]["speed"]["source"], "manual");
  ASSERT_EQ(run("set param " + in_quotes(set) + " walk speed --clear").exit_code, 0);
  j = info(set);
  EXPECT_NEAR(parameter(j, "walk", "speed"), computed, 1e-9);
  EXPECT_EQ(example_named(j, "walk")["parameters"]["speed"]["source"], "computed");
}

TEST_F(MotionSetCommands, ValidateListsEveryProblemAndFails) {
  const std::string set = walk_set();
  ASSERT_EQ(run("set add " + in_quotes(set) + " " + in_quotes(bandai("run_feminine")) +
                " --module locomotion --cycles middle --name run")
                .exit_code,
            0);
  // Drop the run's middle keyframe by hand: its sequence no longer matches the walk's.
  const json j = info(set);
  const json& keys = example_named(j, "run")["keyframes"];
  ASSERT_EQ(keys.size(), 3u);
  const std::string edited = "right_down:" + std::to_string(keys[0][1].get<double>()) +
                             ",right_down:" + std::to_string(keys[2][1].get<double>());
  ASSERT_EQ(run("set mark " + in_quotes(set) + " --example run --keyframes " + edited).exit_code,
            0);
  const auto r = run("set validate --json " + in_quotes(set));
  EXPECT_EQ(r.exit_code, 1);
  const json v = json::parse(r.out);
  ASSERT_EQ(v["problems"].size(), 1u) << v;
  EXPECT_EQ(v["problems"][0]["example"], "run");
  EXPECT_EQ(v["problems"][0]["frame"].get<double>(), keys[2][1].get<double>());
  EXPECT_THAT(v["problems"][0]["message"].get<std::string>(),
              ::testing::HasSubstr("expected left_down, found right_down"));
  // Export refuses the same set.
  EXPECT_EQ(run("export " + in_quotes(set) + " -o " + in_quotes(path("x.pmpkg"))).exit_code, 2);
  EXPECT_FALSE(fs::exists(path("x.pmpkg")));
}

TEST_F(MotionSetCommands, NewerSchemaIsRefusedWithAClearMessage) {
  const std::string set = walk_set();
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(set.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE meta SET value = '99' WHERE key = 'schema_version'", nullptr,
                         nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  const auto r = run("set info " + in_quotes(set));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, set + ": schema version 99 is newer than this penmime understands (" +
                       std::to_string(kSchemaVersion) + "); update penmime\n");
}

// The robot's mesh as the importer gives it, normalised like its clips.
SkinnedMesh imported_robot_mesh(const std::string& path) {
  Asset asset = import_file(path);
  apply_world_frame(asset, detect_world_frame(asset, {}));
  return skinned_mesh(asset).value();
}

TEST_F(MotionSetCommands, SkinnedMeshOfTheFirstGltfRoundTrips) {
  PENMIME_SHARED_OR_SKIP(robot, "gltf/RobotExpressive.glb");
  const std::string set = path("robot.pmset.sqlite");
  ASSERT_EQ(run("set new " + in_quotes(set) + " --name robot").exit_code, 0);
  const auto r = run("set add " + in_quotes(set) + " " + in_quotes(robot) + " --clip Idle");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, ::testing::HasSubstr("added the skinned mesh of " + robot));
  const SkinnedMesh expected = imported_robot_mesh(robot);
  MotionSetDb db = MotionSetDb::open(set, false);
  const std::optional<SkinnedMesh> mesh = db.mesh();
  ASSERT_TRUE(mesh);
  EXPECT_EQ(mesh->vertex_count(), 7214u);  // every primitive of the file (its README)
  EXPECT_EQ(mesh->indices.size(), 9711u);
  EXPECT_EQ(mesh->positions, expected.positions);
  EXPECT_EQ(mesh->normals, expected.normals);
  EXPECT_EQ(mesh->joints, expected.joints);
  EXPECT_EQ(mesh->weights, expected.weights);
  EXPECT_EQ(mesh->indices, expected.indices);
  EXPECT_EQ(mesh->inverse_binds, expected.inverse_binds);
  ASSERT_EQ(mesh->inverse_binds.size(), size_t(db.skeleton().joint_count()));
  for (const Eigen::Vector4f& w : mesh->weights) ASSERT_NEAR(w.sum(), 1.0f, 1e-5f);
}

TEST_F(MotionSetCommands, VersionOneSetMigratesAndTakesAMesh) {
  PENMIME_SHARED_OR_SKIP(robot, "gltf/RobotExpressive.glb");
  // A version 1 file is a current one without the history, mesh and borrowed tables.
  const std::string set = walk_set();
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(set.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, test::older_schema_sql(1).c_str(), nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  const auto refused = run("set info " + in_quotes(set));
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_THAT(refused.err, ::testing::HasSubstr("needs migrating"));
  EXPECT_FALSE(MotionSetDb::open(set, true).mesh());
  EXPECT_EQ(run("set config " + in_quotes(set) + " speed_gain 0.5").exit_code, 0);  // migrates
  EXPECT_EQ(run("set info " + in_quotes(set)).exit_code, 0);
  // Bandai's skeleton is not the robot's: no mesh joins the set.
  EXPECT_EQ(run("set add " + in_quotes(set) + " " + in_quotes(robot)).exit_code, 2);
  EXPECT_FALSE(MotionSetDb::open(set, false).mesh());
}

TEST_F(MotionSetCommands, RecipeErrorsNameTheLineOrTheElement) {
  const std::string recipe = path("bad.json");
  std::ofstream(recipe)
      << "{\n  \"name\": \"x\",\n  \"examples\": [\n    {\"file\": \"a.bvh\",}\n  ]\n}\n";
  auto r = run("build " + in_quotes(recipe) + " --data " + in_quotes(dir_.string()) + " -o " +
               in_quotes(path("out.pmset.sqlite")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::StartsWith(recipe + ":4: syntax error"));
  std::ofstream(recipe) << R"({"examples": [{"file": "a.bvh", "module": "walk"}]})";
  r = run("build " + in_quotes(recipe) + " --data " + in_quotes(dir_.string()) + " -o " +
          in_quotes(path("out.pmset.sqlite")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, ::testing::StartsWith(recipe + ": examples[0].module: unknown module 'walk'"));
  EXPECT_FALSE(fs::exists(path("out.pmset.sqlite")));
}

// A number beyond double range escaped as nlohmann's out_of_range exception
// (found by fuzz_recipe); a key holding a newline gave a two-line message.
TEST(RecipeReader, OverflowingNumbersAndControlCharactersGiveOneLine) {
  const auto error_of = [](const std::string& text) {
    try {
      parse_recipe(text, "r.json");
    } catch (const ImportError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(error_of(R"({"examples": [{"file": "a.bvh", "module": "standing", "units": 6e666}]})"),
            "r.json: number overflow parsing '6e666'");
  EXPECT_EQ(error_of("{\"bad\\nkey\": 1, \"examples\": []}"),
            "r.json: recipe: unknown key 'bad?key' (known: name, config, examples, borrow)");
}

}  // namespace
}  // namespace penmime
