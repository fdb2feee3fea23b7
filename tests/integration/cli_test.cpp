// The `penmime` command as a user runs it: output formats of DESIGN §8 and exit codes.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "test_support.h"

namespace penmime {
namespace {

using nlohmann::ordered_json;
using test::run_penmime;

std::vector<ordered_json> json_lines(const std::string& text) {
  std::vector<ordered_json> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(ordered_json::parse(line));
  return out;
}

void expect_position(const ordered_json& p, float x, float y, float z) {
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p[0].get<double>(), x, 1e-6);
  EXPECT_NEAR(p[1].get<double>(), y, 1e-6);
  EXPECT_NEAR(p[2].get<double>(), z, 1e-6);
}

TEST(Cli, FkPrintsOneJsonLinePerFrameInSkeletonOrder) {
  const auto r =
      run_penmime("fk '" + test::fixture("channel_orders.bvh") + "' --units 0.01 --frames 1:1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = json_lines(r.out);
  ASSERT_EQ(lines.size(), 1u);
  const ordered_json& l = lines[0];
  std::vector<std::string> keys;
  for (auto it = l.begin(); it != l.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"frame", "t", "joints"}));
  EXPECT_EQ(l["frame"], 1);
  EXPECT_DOUBLE_EQ(l["t"].get<double>(), 0.5);
  std::vector<std::string> joints;
  for (auto it = l["joints"].begin(); it != l["joints"].end(); ++it) joints.push_back(it.key());
  EXPECT_EQ(joints, (std::vector<std::string>{"Hips", "A", "B", "B_end", "C", "C_end"}));
  // The hand-worked positions of bvh_reader_test.cpp, in metres.
  expect_position(l["joints"]["Hips"], 0.01f, 0.02f, 0.03f);
  expect_position(l["joints"]["B_end"], -0.09f, 0.07f, 0.13f);
}

TEST(Cli, FkRawKeepsFileUnits) {
  const auto r = run_penmime("fk '" + test::fixture("channel_orders.bvh") + "' --raw --frames 0:1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = json_lines(r.out);
  ASSERT_EQ(lines.size(), 2u);
  expect_position(lines[1]["joints"]["B"], -9, 2, 13);
}

TEST(Cli, FkNormalisesSharedCmuToMetres) {
  PENMIME_SHARED_OR_SKIP(path, "mocap/cmu/131_01.bvh");
  const auto raw = json_lines(run_penmime("fk '" + path + "' --raw --frames 10:10").out);
  const auto metric = json_lines(run_penmime("fk '" + path + "' --frames 10:10").out);
  ASSERT_EQ(raw.size(), 1u);
  ASSERT_EQ(metric.size(), 1u);
  const double s = 0.0254 / 0.45;
  for (const std::string joint : {"Hips", "LeftToe_end", "Head_end", "RThumb_end"})
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(metric[0]["joints"][joint][k].get<double>(),
                  raw[0]["joints"][joint][k].get<double>() * s, 1e-4)
          << joint;
}

TEST(Cli, InspectJsonReportsUnitsHeightAndClips) {
  PENMIME_SHARED_OR_SKIP(path, "mocap/bandai-1/dataset-1_run_normal_001.bvh");
  const auto r = run_penmime("inspect --json '" + path + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["format"], "bvh");
  EXPECT_EQ(j["units"]["name"], "cm");
  EXPECT_EQ(j["axes"]["up"], "+Y");
  EXPECT_EQ(j["joint_count"], 27);
  EXPECT_EQ(j["clips"][0]["frames"], 24);
  EXPECT_NEAR(j["clips"][0]["fps"].get<double>(), 30.0, 1e-3);
  EXPECT_GT(j["standing_height_m"].get<double>(), 1.2);
}

TEST(Cli, InspectTextNamesUnitsAndHeight) {
  PENMIME_SHARED_OR_SKIP(path, "gltf/RobotExpressive.glb");
  const auto r = run_penmime("inspect '" + path + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("units: m "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("standing height:"), std::string::npos);
  EXPECT_NE(r.out.find("Walking"), std::string::npos);
  EXPECT_NE(r.out.find("meshes:"), std::string::npos);
}

TEST(Cli, BadUsageExitsTwoWithOneLine) {
  const std::string fixture = "'" + test::fixture("channel_orders.bvh") + "'";
  for (const std::string args :
       {std::string("fk ") + fixture + " --raw --frames 3:9",
        std::string("fk ") + fixture + " --raw --clip nope",
        std::string("fk ") + fixture + " --raw --clip ''",  // once the first clip
        std::string("fk ") + fixture + " --up sideways", std::string("inspect /no/such/file.bvh"),
        std::string("nonsense"), std::string("inspect")}) {
    SCOPED_TRACE(args);
    const auto r = run_penmime(args);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_TRUE(r.out.empty());
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
  }
}

// CLI11 reads a uint64 with strtoull, which wraps -1 and saturates past
// 2^64; an empty --family once meant every family.
TEST(Cli, GesturesRefusesSeedsItWouldChangeAndAnEmptyFamily) {
  for (const std::string option :
       {"--seed -1", "--seed 18446744073709551616", "--seed 12abc", "--family ''"}) {
    const auto r = run_penmime("gestures /no/such.pmpkg " + option);
    test::expect_refused(r, option.substr(0, option.find(' ')), option);
  }
}

TEST(Cli, HelpExitsZero) {
  const auto r = run_penmime("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("inspect"), std::string::npos);
  EXPECT_NE(r.out.find("fk"), std::string::npos);
}

// Found by the third adversarial pass: the --map of retarget and set borrow
// is read like every input (a FIFO once blocked, /dev/zero was read whole)
// and its errors are one line of penmime's own, exit 2.
TEST(Cli, JointMapsAreReadLikeEveryInput) {
  namespace fs = std::filesystem;
  const fs::path dir = test::fresh_test_dir("map");
  const std::string bvh = test::in_quotes(test::fixture("stick_figure.bvh"));
  const fs::path out = dir / "o.bvh";
  ASSERT_EQ(::mkfifo((dir / "fifo.json").c_str(), 0644), 0);
  fs::create_symlink("/dev/zero", dir / "zero.json");
  fs::create_directory(dir / "folder.json");
  test::write_text(dir / "lfs.json", "version https://git-lfs.github.com/spec/v1\noid sha256:0\n");
  test::write_text(dir / "bad.json", "{\"source\": {}}\n}");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"fifo.json", "fifo.json: not a regular file"},
      {"zero.json", "zero.json: not a regular file"},
      {"folder.json", "folder.json: is a folder, not a file"},
      {"lfs.json", "lfs.json: a Git LFS pointer"},
      {"bad.json", "bad.json:2: syntax error"}};
  for (const auto& [map, message] : cases) {
    const auto r = run_penmime("retarget " + bvh + " --to " + bvh + " -o " + test::in_quotes(out) +
                               " --map " + test::in_quotes(dir / map));
    test::expect_refused(r, message, map);
    EXPECT_EQ(r.err.find("json.exception"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(out));
}

// Found by the adversarial pass of 25 December: an example of a one-frame
// clip broke the schema's CHECK (last_frame > first_frame), and `set add`
// said "query failed: a value breaks the set's rules (the set may be
// damaged)" of a set that was not.
TEST(Cli, AnExampleOfAOneFrameClipIsRefusedInPenmimesWords) {
  namespace fs = std::filesystem;
  const fs::path dir = test::fresh_test_dir("one-frame");
  const std::string bvh = test::file_contents(test::fixture("stick_figure.bvh"));
  const size_t frames = bvh.find("Frames: 5");
  ASSERT_NE(frames, std::string::npos);
  const size_t first_frame = bvh.find('\n', bvh.find("Frame Time:")) + 1;
  std::string one = bvh.substr(0, bvh.find('\n', first_frame) + 1);
  one.replace(frames, 9, "Frames: 1");
  test::write_text(dir / "one.bvh", one);
  const std::string set = test::in_quotes(dir / "s.pmset.sqlite");
  ASSERT_EQ(run_penmime("set new " + set + " --name s").exit_code, 0);
  const std::string before = test::file_contents(dir / "s.pmset.sqlite");
  const auto r = run_penmime("set add " + set + " " + test::in_quotes(dir / "one.bvh") +
                             " --units 0.01 --module standing");
  test::expect_refused(r, "one.bvh: clip 'one' has 1 frame(s); an example needs at least 2");
  EXPECT_EQ(r.err.find("damaged"), std::string::npos) << r.err;
  EXPECT_TRUE(test::file_contents(dir / "s.pmset.sqlite") == before);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace penmime
