// The causes the second adversarial pass of issue 21 found after the first
// round of fixes: empty output paths, links, NaN options, a pen trace of
// another version, over-long HID reports, skeletons without legs, NUL-padded
// and non-UTF-8 BVH files, roots beyond the package's bounds, and exports the
// runtime would refuse. Each is refused with one line and exit code 2, and
// nothing is left on disk.

#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;
using test::run_penmime;

using test::expect_refused;
using test::in_quotes;
using test::write_text;

// The stick-figure fixture with every frame line passed through `change`.
std::string with_frames(const std::function<std::string(const std::string&)>& change) {
  return test::with_bvh_frames(test::file_contents(test::fixture("stick_figure.bvh")), change);
}

// `bvh` with every OFFSET from `from` to MOTION scaled by `factor`.
std::string with_scaled_offsets(std::string bvh, size_t from, double factor) {
  const size_t motion = bvh.find("MOTION");
  for (size_t at = bvh.find("OFFSET ", from); at < motion; at = bvh.find("OFFSET ", at + 1)) {
    const size_t end = bvh.find('\n', at);
    std::istringstream in(bvh.substr(at + 7, end - at - 7));
    double x = 0, y = 0, z = 0;
    in >> x >> y >> z;
    std::ostringstream out;
    out << "OFFSET " << x * factor << " " << y * factor << " " << z * factor;
    bvh.replace(at, end - at, out.str());
  }
  return bvh;
}

class HostileArguments : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::fresh_test_dir("hostile-arguments"); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

// A file's name need not be UTF-8; --json failed on it with nlohmann's
// "invalid UTF-8 byte" and exit 1 (adversarial pass 5, C5). It prints, the bad
// byte shown as U+FFFD.
TEST_F(HostileArguments, JsonOutputsPrintFileNamesThatAreNotUtf8) {
  const fs::path bvh = dir_ / "q\xff" / "walk.bvh";  // a clip's name, the stem, must be UTF-8
  fs::create_directories(bvh.parent_path());
  fs::copy_file(test::fixture("stick_figure.bvh"), bvh);
  const std::string set = in_quotes(dir_ / "s.pmset.sqlite");
  ASSERT_EQ(run_penmime("set new " + set + " --name s").exit_code, 0);
  const test::CommandResult add =
      run_penmime("set add " + set + " " + in_quotes(bvh) + " --units 0.01 --module locomotion");
  ASSERT_EQ(add.exit_code, 0) << add.err;
  for (const std::string command :
       {"inspect --json --units 0.01 " + in_quotes(bvh), "set info --json " + set}) {
    const test::CommandResult r = run_penmime(command);
    EXPECT_EQ(r.exit_code, 0) << command << ": " << r.err;
    EXPECT_NE(r.out.find("q\xef\xbf\xbd/walk.bvh"), std::string::npos) << command << ": " << r.out;
  }
}

// A source with legs of no length, or a skeleton a millionth of the target's,
// was retargeted into NaN or an 11935 m translation that penmime then refused
// to read (adversarial pass 5, C6): refused, nothing written.
TEST_F(HostileArguments, RetargetRefusesSourcesWhoseLegsCannotScaleTheMotion) {
  const std::string figure = test::file_contents(test::fixture("stick_figure.bvh"));
  write_text(dir_ / "zero_legs.bvh",
             with_scaled_offsets(figure, figure.find("JOINT LeftUpLeg"), 0));
  write_text(
      dir_ / "tiny.bvh",
      test::with_bvh_frames(with_scaled_offsets(figure, 0, 1e-6), [](const std::string& line) {
        std::istringstream in(line);
        double x, y, z;
        in >> x >> y >> z;
        std::ostringstream out;
        out << x * 1e-6 << " " << y * 1e-6 << " " << z * 1e-6 << in.rdbuf();
        return out.str();
      }));
  for (const char* source : {"zero_legs.bvh", "tiny.bvh"}) {
    const std::string command = "retarget " + in_quotes(dir_ / source) + " --units 0.01 --to " +
                                in_quotes(test::fixture("stick_figure.bvh")) + " -o " +
                                in_quotes(dir_ / "out.bvh");
    expect_refused(run_penmime(command), "cannot retarget onto", command);
    EXPECT_FALSE(fs::exists(dir_ / "out.bvh")) << command;
    EXPECT_TRUE(test::temporary_files(dir_).empty()) << command;
  }
}

TEST_F(HostileArguments, EmptyOutputPathsAreRefusedBeforeAnythingRuns) {
  const std::string set = in_quotes(PENMIME_STUDIO_SET);
  const std::string package = in_quotes(PENMIME_STUDIO_PACKAGE);
  const std::string trace = in_quotes(std::string(PENMIME_TRACES) + "/fast_stroke.pen.csv");
  const std::string bvh = in_quotes(test::fixture("stick_figure.bvh"));
  const std::vector<std::string> commands = {
      "export " + set + " -o ''",
      "set new '' --name x",
      "synth -o ''",
      "run " + package + " --pen " + trace + " --log ''",
      "run " + package + " --pen " + trace + " -o ''",
      "metrics " + package + " --pen " + trace + " --report ''",
      "retarget " + bvh + " --to " + bvh + " -o ''",
      "build '" PENMIME_TRACES "/recipe.json' --data . -o ''",
  };
  for (const std::string& command : commands)
    expect_refused(run_penmime(command), "empty path", command);
  EXPECT_FALSE(fs::exists(".tmp-new"));
}

TEST_F(HostileArguments, SetNewNeverReplacesALink) {
  fs::create_symlink(dir_ / "nowhere", dir_ / "link.pmset.sqlite");
  expect_refused(run_penmime("set new " + in_quotes(dir_ / "link.pmset.sqlite") + " --name x"),
                 "already exists");
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.pmset.sqlite"));
  EXPECT_FALSE(fs::exists(dir_ / "nowhere"));
  expect_refused(run_penmime("set new " + in_quotes(dir_ / "s.pmset.sqlite") + " --name 'a\tb'"),
                 "the set's name has a control character");
  EXPECT_FALSE(fs::exists(dir_ / "s.pmset.sqlite"));
}

TEST_F(HostileArguments, NotANumberIsNoFrameRateOrDuration) {
  const std::string run = "run " + in_quotes(PENMIME_STUDIO_PACKAGE) + " --pen " +
                          in_quotes(std::string(PENMIME_TRACES) + "/fast_stroke.pen.csv");
  for (const char* option : {"--fps", "--max-duration"})
    for (const char* value : {"nan", "inf", "-nan"})
      expect_refused(run_penmime(run + " " + option + " " + value), "expected a number from",
                     std::string(option) + " " + value);
}

TEST_F(HostileArguments, APenTraceOfAnotherVersionIsRefused) {
  const std::string trace =
      test::file_contents(std::string(PENMIME_TRACES) + "/fast_stroke.pen.csv");
  const size_t version = trace.find("# penmime pen trace 1");
  ASSERT_NE(version, std::string::npos);
  for (const char* other : {"2", "1.5", "10"}) {
    std::string changed = trace;
    changed.replace(version, 21, std::string("# penmime pen trace ") + other);
    write_text(dir_ / "t.pen.csv", changed);
    expect_refused(run_penmime("run " + in_quotes(PENMIME_STUDIO_PACKAGE) + " --pen " +
                               in_quotes(dir_ / "t.pen.csv")),
                   "this penmime reads version 1 only", other);
  }
}

TEST_F(HostileArguments, AHidReportLongerThanItsDescriptorSaysIsRefused) {
  PENMIME_SHARED_OR_SKIP(path, "hid/wacom_pth660_v145.rdesc");
  std::string hex = "10";
  for (int k = 0; k < 26; ++k) hex += "00";
  const std::string decode = "tablet decode " + in_quotes(path) + " --report ";
  EXPECT_EQ(run_penmime(decode + hex).exit_code, 0);
  for (int extra : {1, 5000, 60000}) {
    std::string longer = hex;
    for (int k = 0; k < extra; ++k) longer += "00";
    expect_refused(run_penmime(decode + longer), "bytes, expected 27", std::to_string(extra));
  }
}

TEST_F(HostileArguments, ASkeletonWithoutLegsIsTheInputsFault) {
  write_text(dir_ / "snake.bvh",
             "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 6 Xposition Yposition Zposition "
             "Zrotation Xrotation Yrotation\n JOINT Spine\n {\n  OFFSET 0 10 0\n  CHANNELS 3 "
             "Zrotation Xrotation Yrotation\n  End Site\n  {\n   OFFSET 0 10 0\n  }\n }\n}\n"
             "MOTION\nFrames: 3\nFrame Time: 0.033333\n0 90 0 0 0 0 0 0 0\n1 90 0 0 0 0 0 0 0\n"
             "2 90 0 0 0 0 0 0 0\n");
  const std::string set = in_quotes(dir_ / "s.pmset.sqlite");
  ASSERT_EQ(run_penmime("set new " + set + " --name s").exit_code, 0);
  const std::string before = test::file_contents(dir_ / "s.pmset.sqlite");
  expect_refused(run_penmime("set add " + set + " " + in_quotes(dir_ / "snake.bvh") +
                             " --units 0.01 --module standing"),
                 "leg");
  EXPECT_TRUE(test::file_contents(dir_ / "s.pmset.sqlite") == before);
}

TEST_F(HostileArguments, ABvhPaddedWithNulsIsRefusedAtTheFirstNul) {
  const std::string bvh = test::file_contents(test::fixture("stick_figure.bvh"));
  const auto lines = std::count(bvh.begin(), bvh.end(), '\n');
  write_text(dir_ / "padded.bvh", bvh + std::string(size_t{64} << 20, '\0'));
  expect_refused(run_penmime("inspect " + in_quotes(dir_ / "padded.bvh")),
                 "padded.bvh:" + std::to_string(lines + 1) + ": a NUL byte");
}

TEST_F(HostileArguments, AJointNameThatIsNotTextIsRefusedWithItsLine) {
  std::string bvh = test::file_contents(test::fixture("stick_figure.bvh"));
  const size_t joint = bvh.find("JOINT ") + 6;
  for (const std::string bad : {"Sp\xffine", "Sp\x1b[2Jine", "Sp\xc0\xafine"}) {
    std::string changed = bvh;
    changed.insert(joint, bad);
    write_text(dir_ / "named.bvh", changed);
    for (const char* command : {"inspect --json ", "fk "}) {
      const test::CommandResult r = run_penmime(command + in_quotes(dir_ / "named.bvh"));
      expect_refused(r, "JOINT's name ", command);
      EXPECT_EQ(r.err.find("json.exception"), std::string::npos) << r.err;
    }
  }
}

// 1e7 cm is 100 km: beyond what a package holds, so import refuses it,
// rather than export failing later (D3).
TEST_F(HostileArguments, ARootBeyondThePackagesBoundsIsRefusedAtImport) {
  const std::string set = in_quotes(dir_ / "s.pmset.sqlite");
  ASSERT_EQ(run_penmime("set new " + set + " --name s").exit_code, 0);
  const std::string before = test::file_contents(dir_ / "s.pmset.sqlite");
  for (const char* x : {"1e7", "1e30", "3.4e38"}) {
    write_text(dir_ / "far.bvh", with_frames([&](const std::string& line) {
                 return x + line.substr(line.find(' '));
               }));
    expect_refused(run_penmime("set add " + set + " " + in_quotes(dir_ / "far.bvh") +
                               " --units 0.01 --module locomotion"),
                   "beyond ±10000 m", x);
  }
  EXPECT_TRUE(test::file_contents(dir_ / "s.pmset.sqlite") == before);
}

// Clips of 10 s a frame (the limit) make a basis whose scales exceed what a
// package holds: export says so with exit code 2 and writes nothing.
TEST_F(HostileArguments, AnExportTheRuntimeWouldRefuseIsTheSetsFault) {
  const fs::path clips = dir_ / "clips";
  ASSERT_EQ(run_penmime("synth -o " + in_quotes(clips)).exit_code, 0);
  for (const char* name : {"walk", "run", "stand", "jump_high"}) {
    std::string bvh = test::file_contents(clips / (std::string(name) + ".bvh"));
    const size_t at = bvh.find("Frame Time:");
    bvh.replace(at, bvh.find('\n', at) - at, "Frame Time: 10");
    write_text(clips / (std::string(name) + ".bvh"), bvh);
  }
  write_text(dir_ / "r.json", R"({"name": "t", "examples": [
      {"file": "walk.bvh", "module": "locomotion", "segment": "cycle", "units": 0.01},
      {"file": "run.bvh", "module": "locomotion", "segment": "cycle", "units": 0.01},
      {"file": "stand.bvh", "module": "standing", "units": 0.01},
      {"file": "jump_high.bvh", "module": "jump", "units": 0.01}]})");
  const std::string set = in_quotes(dir_ / "s.pmset.sqlite");
  ASSERT_EQ(run_penmime("build " + in_quotes(dir_ / "r.json") + " --data " + in_quotes(clips) +
                        " -o " + set)
                .exit_code,
            0);
  // Frames of 10 s leave the walks without travel: set validate says so
  // first, and export refuses what validate refuses.
  expect_refused(run_penmime("export " + set + " -o " + in_quotes(dir_ / "p.pmpkg")),
                 "s.pmset.sqlite: not exported: walk@5-35: frame 5: locomotion example");
  EXPECT_FALSE(fs::exists(dir_ / "p.pmpkg"));
}

// The third adversarial pass: what a write would put in a set must be what
// the next open accepts, a set's own SQL never runs, and the side files of
// a set are its inputs before they exist.
TEST_F(HostileArguments, AClipNearTheBoundNeverBricksTheSet) {
  const std::string set = in_quotes(dir_ / "s.pmset.sqlite");
  ASSERT_EQ(run_penmime("set new " + set + " --name s").exit_code, 0);
  // 999,999.9 cm: inside the bound as read; the feet's travel added in place
  // of the (still) root pushes it past, and the insert refuses it.
  write_text(dir_ / "near.bvh", with_frames([](const std::string& line) {
               return "999999.9" + line.substr(line.find(' '));
             }));
  const test::CommandResult add =
      run_penmime("set add " + set + " " + in_quotes(dir_ / "near.bvh") +
                  " --units 0.01 --module locomotion --root-motion from-feet");
  if (add.exit_code == 0)
    EXPECT_EQ(run_penmime("set info " + set).exit_code, 0) << "the set no longer opens";
  else
    expect_refused(add, "beyond ±10000 m");
  EXPECT_EQ(run_penmime("set info " + set).exit_code, 0);
}

TEST_F(HostileArguments, ATriggerStoredInASetNeverRuns) {
  const fs::path copy = dir_ / "s.pmset.sqlite";
  fs::copy_file(PENMIME_STUDIO_SET, copy);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(copy.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(
      sqlite3_exec(db, "CREATE TRIGGER wipe AFTER INSERT ON config BEGIN DELETE FROM clip; END",
                   nullptr, nullptr, nullptr),
      SQLITE_OK);
  sqlite3_close(db);
  const std::string before = test::file_contents(copy);
  expect_refused(run_penmime("set config " + in_quotes(copy) + " speed_gain 0.5"),
                 "'wipe' is a trigger or view");
  EXPECT_TRUE(test::file_contents(copy) == before);
}

TEST_F(HostileArguments, ASetsSideFilesAreItsInputsBeforeTheyExist) {
  const fs::path copy = dir_ / "s.pmset.sqlite";
  fs::copy_file(PENMIME_STUDIO_SET, copy);
  for (const char* side : {"-wal", "-shm"})
    expect_refused(
        run_penmime("export " + in_quotes(copy) + " -o " + in_quotes(copy.string() + side)),
        std::string("is the ") + side + " file of the input");
}

TEST_F(HostileArguments, TheDocumentedConfigMinimumsAreAccepted) {
  const fs::path copy = dir_ / "s.pmset.sqlite";
  fs::copy_file(PENMIME_STUDIO_SET, copy);
  for (const char* setting :
       {"filter_alpha 0.001", "responsive_alpha 0.001", "jump_max_press 0.05"})
    EXPECT_EQ(run_penmime("set config " + in_quotes(copy) + " " + setting).exit_code, 0) << setting;
  EXPECT_EQ(
      run_penmime("export " + in_quotes(copy) + " -o " + in_quotes(dir_ / "p.pmpkg")).exit_code, 0);
}

TEST_F(HostileArguments, APathTheSystemRefusesIsTheInputsFault) {
  write_text(dir_ / "file", "x");
  expect_refused(
      run_penmime("set new " + in_quotes(dir_ / "file" / "s.pmset.sqlite") + " --name s"),
      "penmime: ");
  expect_refused(
      run_penmime("set new " + in_quotes(dir_ / (std::string(300, 'n') + ".pmset.sqlite")) +
                  " --name s"),
      "File name too long");
}

// An hour at 1000 fps is inside both bounds, but what -o and --log keep
// would not fit in memory: refused before the replay starts.
TEST_F(HostileArguments, AReplayTooLongToKeepIsRefusedBeforeItStarts) {
  write_text(dir_ / "t.pen.csv",
             "# penmime pen trace 1\nt,x,y,pressure,tilt_x,tilt_y,buttons,in_range\n"
             "0,100,100,0.5,0,0,0,1\n3000,100,100,0.5,0,0,0,1\n");
  const std::string run = "run " + in_quotes(PENMIME_STUDIO_PACKAGE) + " --pen " +
                          in_quotes(dir_ / "t.pen.csv") + " --fps 1000 ";
  for (const std::string& output :
       {"--log " + in_quotes(dir_ / "l.jsonl"), "-o " + in_quotes(dir_ / "m.bvh")})
    expect_refused(run_penmime(run + output), "lower --fps or shorten the trace", output);
  EXPECT_FALSE(fs::exists(dir_ / "l.jsonl"));
  EXPECT_FALSE(fs::exists(dir_ / "m.bvh"));
}

// Four lines must not buy minutes of replay: 2 x 10^7 frames are refused
// before the first, with or without an output.
TEST_F(HostileArguments, AReplayOfMoreFramesThanAClipIsRefusedBeforeItStarts) {
  write_text(dir_ / "t.pen.csv",
             "# penmime pen trace 1\nt,x,y,pressure,tilt_x,tilt_y,buttons,in_range\n"
             "0,100,100,0.5,0,0,0,1\n20000,100,100,0.5,0,0,0,1\n");
  expect_refused(run_penmime("run " + in_quotes(PENMIME_STUDIO_PACKAGE) + " --pen " +
                             in_quotes(dir_ / "t.pen.csv") + " --fps 1000 --max-duration 1e6"),
                 "more than the limit of 10^7 frames");
}

}  // namespace
}  // namespace penmime
