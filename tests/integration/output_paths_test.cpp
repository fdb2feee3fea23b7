// An output never replaces one of the command's inputs, nor anything but a
// regular file: refused with exit code 2 before anything is written.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "penmime/pipeline/file_write.h"
#include "test_support.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;
using test::run_penmime;

const auto q = test::in_quotes;

// Copies of a real set, package, trace and recipe in a folder of the test's own.
struct Inputs {
  fs::path dir = test::fresh_test_dir("outputs");
  fs::path set = dir / "studio.pmset.sqlite";
  fs::path package = dir / "studio.pmpkg";
  fs::path trace = dir / "slow.pen.csv";
  fs::path recipe = dir / "recipe.json";
  Inputs() {
    fs::copy_file(PENMIME_STUDIO_SET, set);
    fs::copy_file(PENMIME_STUDIO_PACKAGE, package);
    fs::copy_file(std::string(PENMIME_TRACES) + "/slow_stroke.pen.csv", trace);
    fs::copy_file(std::string(PENMIME_RECIPES) + "/bandai_feminine.json", recipe);
  }
};

// Runs `args`; expects exit 2 with `message` on stderr and `kept` unchanged.
void expect_refused(const std::string& args, const fs::path& kept, const std::string& message) {
  const std::string before = test::file_contents(kept);
  const auto r = run_penmime(args);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
  EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(test::file_contents(kept), before) << args;
}

const std::string kSame = "is also an input of this command; choose another output";

TEST(OutputPaths, ExportOverItsSetIsRefused) {
  Inputs in;
  expect_refused("export " + q(in.set) + " -o " + q(in.set), in.set, kSame);
}

TEST(OutputPaths, RunLogOrMotionOverAnInputIsRefused) {
  Inputs in;
  const std::string run = "run " + q(in.package) + " --pen " + q(in.trace);
  expect_refused(run + " --log " + q(in.package), in.package, kSame);
  expect_refused(run + " --log " + q(in.trace), in.trace, kSame);
  // A .bvh name for the package, by a hard link: the same file however spelled.
  const fs::path link = in.dir / "motion.bvh";
  fs::create_hard_link(in.package, link);
  expect_refused(run + " -o " + q(link), in.package,
                 "is the same file as the input " + in.package.string());
}

TEST(OutputPaths, BuildOverItsRecipeIsRefusedEvenWithForce) {
  Inputs in;
  expect_refused(
      "build " + q(in.recipe) + " --data " + q(in.dir) + " -o " + q(in.recipe) + " --force",
      in.recipe, kSame);
}

TEST(OutputPaths, MetricsReportOverItsPackageIsRefused) {
  Inputs in;
  const fs::path html = in.dir / "p.html";
  fs::copy_file(in.package, html);
  expect_refused("metrics " + q(html) + " --report " + q(html), html, kSame);
}

TEST(OutputPaths, ALinkToAnInputIsRefused) {
  Inputs in;
  const fs::path link = in.dir / "out.pmpkg";
  fs::create_symlink(in.set, link);
  expect_refused("export " + q(in.set) + " -o " + q(link), in.set,
                 "is the same file as the input " + in.set.string());
}

// Renaming over a device or a folder would replace it with a file.
TEST(OutputPaths, NonRegularOutputsAreRefused) {
  Inputs in;
  const std::string not_regular = "not a regular file; an output is written only as a file";
  expect_refused("export " + q(in.set) + " -o /dev/null", in.set, not_regular);
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  expect_refused("run " + q(in.package) + " --pen " + q(in.trace) + " --log " + q(in.dir),
                 in.package, not_regular);
  EXPECT_TRUE(fs::is_directory(in.dir));
}

// Found by the adversarial pass: a set's -wal file is part of the set, a
// recipe's borrowed set is one of build's inputs, and -o and --log are two
// outputs that must differ.
TEST(OutputPaths, SideFilesBorrowedSetsAndTwoOutputsAreRefused) {
  Inputs in;
  const fs::path wal = in.dir / "studio.pmset.sqlite-wal";
  std::ofstream(wal) << "log";
  expect_refused("export " + q(in.set) + " -o " + q(wal), wal, "is the -wal file of the input");
  const fs::path recipe = in.dir / "borrow.json";
  fs::copy_file(test::fixture("stick_figure.bvh"), in.dir / "stick.bvh");
  std::ofstream(recipe)
      << R"({"name": "b", "examples": [{"file": "stick.bvh", "module": "standing"}],
    "borrow": [{"from": "studio.pmset.sqlite", "module": "jump"}]})";
  expect_refused("build " + q(recipe) + " --data " + q(in.dir) + " -o " + q(in.set) + " --force",
                 in.set, kSame);
  const fs::path out = in.dir / "x.bvh";
  const auto r = run_penmime("run " + q(in.package) + " --pen " + q(in.trace) + " --log " + q(out) +
                             " -o " + q(out));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--log and -o name the same file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

// Found by the third adversarial pass: ".." and "./" spell the same file.
TEST(OutputPaths, OtherSpellingsOfSideFilesAndOfTheLogAreRefused) {
  Inputs in;
  fs::create_directory(in.dir / "x");
  for (const std::string side : {"-wal", "-shm", "-journal"}) {
    const fs::path spelled = in.dir / "x" / ".." / ("studio.pmset.sqlite" + side);
    expect_refused("export " + q(in.set) + " -o " + q(spelled), in.set,
                   "is the " + side + " file of the input");
    EXPECT_FALSE(fs::exists(in.dir / ("studio.pmset.sqlite" + side)));
  }
  const std::string run = "run " + q(in.package) + " --pen " + q(in.trace);
  const fs::path out = in.dir / "o.bvh";
  for (const fs::path& log : {in.dir / "." / "o.bvh", in.dir / "x" / ".." / "o.bvh"})
    test::expect_refused(run_penmime(run + " --log " + q(log) + " -o " + q(out)),
                         "--log and -o name the same file");
  EXPECT_FALSE(fs::exists(out));
}

// A set named through a link keeps its side files beside the file the link
// names, where SQLite makes them: those are its side files too.
TEST(OutputPaths, TheSideFilesOfASetNamedThroughALinkAreRefused) {
  Inputs in;
  const fs::path link = in.dir / "linked.pmset.sqlite";
  fs::create_symlink(in.set, link);
  for (const std::string side : {"-wal", "-shm", "-journal"}) {
    const std::string real_side = in.set.string() + side;
    expect_refused("export " + q(link) + " -o " + q(real_side), link.string(),
                   "is the " + side + " file of the input");
    EXPECT_FALSE(fs::exists(real_side));
  }
}

// A temporary name planted beforehand (a link to an outside file) is never
// written through: temporaries are made exclusively under names of their own.
TEST(OutputPaths, APlantedTemporaryNameIsNeverFollowed) {
  Inputs in;
  const fs::path outside = in.dir / "outside.txt", out = in.dir / "o.pmpkg";
  test::write_text(outside, "secret");
  // `exec` keeps the script's pid, the one the old temporary name held.
  const fs::path plant = in.dir / "plant.sh";
  test::write_text(plant, "ln -s " + q(outside) + " " + q(out) + ".tmp-$$\nln " + q(outside) + " " +
                              q(in.dir) + "/.penmime-$$-\nexec '" PENMIME_CLI "' export " +
                              q(in.set) + " -o " + q(out) + " >/dev/null\n");
  ASSERT_EQ(std::system(("sh " + q(plant)).c_str()), 0);
  EXPECT_EQ(test::file_contents(outside), "secret");
  EXPECT_FALSE(fs::is_symlink(out));
  EXPECT_EQ(test::file_contents(out).substr(0, 5), "PMPKG");
}

// Made with mkstemp's O_EXCL, readable like any new file (umask), under a
// short name whatever the output's.
TEST(OutputPaths, ATemporaryIsANewFileWithTheUsualModeAndAShortName) {
  Inputs in;
  const mode_t mask = ::umask(022);
  {
    const Temporary temp((in.dir / std::string(255, 'L')).string(), Temporary::Kind::file);
    struct stat st {};
    ASSERT_EQ(::lstat(temp.path().c_str(), &st), 0);
    EXPECT_TRUE(S_ISREG(st.st_mode));
    EXPECT_EQ(st.st_mode & 0777, 0644u);
    EXPECT_EQ(fs::path(temp.path()).parent_path(), in.dir);
    EXPECT_TRUE(fs::path(temp.path()).filename().string().starts_with(".penmime-"));
  }
  ::umask(mask);
  EXPECT_EQ(test::temporary_files(in.dir), std::vector<std::string>{}) << "removed when done";
}

// Found by the third adversarial pass: the temporary name once added to the
// output's, so a legal name of 255 bytes could not be written.
TEST(OutputPaths, OutputNamesOf255BytesAreWritten) {
  Inputs in;
  const fs::path package = in.dir / (std::string(249, 'L') + ".pmpkg");
  const fs::path set = in.dir / (std::string(242, 'L') + ".pmset.sqlite");
  ASSERT_EQ(package.filename().string().size(), 255u);
  ASSERT_EQ(set.filename().string().size(), 255u);
  const auto exported = run_penmime("export " + q(in.set) + " -o " + q(package));
  EXPECT_EQ(exported.exit_code, 0) << exported.err;
  const auto created = run_penmime("set new " + q(set) + " --name long");
  EXPECT_EQ(created.exit_code, 0) << created.err;
  EXPECT_TRUE(fs::is_regular_file(package));
  EXPECT_TRUE(fs::is_regular_file(set));
  EXPECT_EQ(test::temporary_files(in.dir), std::vector<std::string>{});
}

// Found by the fifth adversarial pass: an output named by a link (dangling,
// or to a set's absent -wal) was replaced by the written file. An output is a
// new or regular file: a link is refused, saying so (and saying which input's
// side file it leads to), and stays as it was, with nothing made where it leads.
TEST(OutputPaths, AnOutputThatIsALinkIsRefusedAndKept) {
  Inputs in;
  const fs::path wal = in.set.string() + "-wal";
  const fs::path regular = in.dir / "old.bvh";
  test::write_text(regular, "old");
  const std::string run = "run " + q(in.package) + " --pen " + q(in.trace);
  const std::string retarget =
      "retarget " + q(test::fixture("stick_figure.bvh")) + " --units 0.01 --to " + q(in.set);
  const std::string link_only =
      "is a symbolic link; an output is written only as a new or "
      "regular file";
  const struct {
    fs::path target;
    std::string command;  // the link's name is added after it
    std::string message;
  } cases[] = {
      {wal, "export " + q(in.set) + " -o ", "is a symbolic link to the -wal file of the input"},
      {in.dir / "gone.pmpkg", "export " + q(in.set) + " -o ", link_only},
      {regular, "export " + q(in.set) + " -o ", link_only},
      {in.dir / "gone.jsonl", run + " --log ", link_only},
      {regular, run + " -o ", link_only},
      {wal, retarget + " -o ", "is a symbolic link to the -wal file of the input"},
      {in.dir / "gone.bvh", retarget + " -o ", link_only},
  };
  int k = 0;
  for (const auto& [target, command, message] : cases) {
    const std::string ext = command.starts_with("export")                ? ".pmpkg"
                            : command.find("--log") != std::string::npos ? ".jsonl"
                                                                         : ".bvh";
    const fs::path link = in.dir / ("link" + std::to_string(k++) + ext);
    fs::create_symlink(target, link);
    const std::string args = command + q(link);
    test::expect_refused(run_penmime(args), link.string() + ": " + message, args);
    EXPECT_TRUE(fs::is_symlink(link)) << args;
    EXPECT_EQ(fs::read_symlink(link), target) << args;
    EXPECT_FALSE(fs::exists(wal)) << args;
    EXPECT_FALSE(fs::exists(in.dir / ("gone" + ext))) << args;
    EXPECT_EQ(test::file_contents(regular), "old") << args;
    EXPECT_EQ(test::temporary_files(in.dir), std::vector<std::string>{}) << args;
  }
}

// The rule refuses only what it must: a new output next to its inputs is written.
TEST(OutputPaths, AFreshOutputIsWritten) {
  Inputs in;
  const fs::path log = in.dir / "run.jsonl";
  const auto r = run_penmime("run " + q(in.package) + " --pen " + q(in.trace) + " --log " + q(log));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(fs::file_size(log), 0u);
}

}  // namespace
}  // namespace penmime
