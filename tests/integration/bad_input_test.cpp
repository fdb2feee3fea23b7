// Every malformed file in tests/fixtures/bad/ must be refused the way DESIGN §8
// says: exit code 2, nothing on stdout, and exactly the one stderr line its
// manifest entry gives (`$FILE` there stands for the path as passed).

#include <filesystem>
#include <fstream>
#include <set>

#include "test_support.h"

namespace penmime {
namespace {

struct BadFile {
  std::string name;      // file name inside tests/fixtures/bad/
  std::string expected;  // the stderr line, with `$FILE` still in it
};

// Test output names the file rather than dumping the struct's bytes.
void PrintTo(const BadFile& bad, std::ostream* os) {
  *os << bad.name;
}

std::string manifest_path() {
  return test::fixture("bad/manifest.tsv");
}

// Lines of manifest.tsv: `name<TAB>expected stderr line`; blank lines and
// lines starting with '#' are skipped.
std::vector<BadFile> read_manifest() {
  std::vector<BadFile> files;
  std::ifstream in(manifest_path());
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    const size_t tab = line.find('\t');
    files.push_back({line.substr(0, tab), tab == std::string::npos ? "" : line.substr(tab + 1)});
  }
  return files;
}

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

std::string shell_quoted(const std::string& s) {
  return "'" + replace_all(s, "'", "'\\''") + "'";
}

// GoogleTest names allow only letters, digits and '_'.
std::string test_name(const ::testing::TestParamInfo<BadFile>& info) {
  std::string name = info.param.name;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

class BadInput : public ::testing::TestWithParam<BadFile> {
 protected:
  // Runs `penmime <command> FILE` and checks the refusal against the manifest.
  void expect_refusal(const std::string& command) {
    const BadFile& bad = GetParam();
    ASSERT_FALSE(bad.expected.empty()) << "manifest line for " << bad.name << " has no message";
    const std::string path = test::fixture("bad/" + bad.name);
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    const test::CommandResult r = test::run_penmime(command + " " + shell_quoted(path));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err, replace_all(bad.expected, "$FILE", path) + "\n");
    EXPECT_EQ(r.out, "");
  }
};

TEST_P(BadInput, InspectRefusesWithTheManifestLine) {
  expect_refusal("inspect");
}

TEST_P(BadInput, FkRefusesTheSameWay) {
  expect_refusal("fk");
}

INSTANTIATE_TEST_SUITE_P(Manifest, BadInput, ::testing::ValuesIn(read_manifest()), test_name);

TEST(BadInputManifest, HasAtLeast25Entries) {
  EXPECT_GE(read_manifest().size(), 25u) << manifest_path();
}

// A fixture without a manifest line would silently test nothing.
TEST(BadInputManifest, ListsEveryBadFixture) {
  std::set<std::string> listed;
  for (const BadFile& f : read_manifest()) listed.insert(f.name);
  for (const auto& entry : std::filesystem::directory_iterator(test::fixture("bad"))) {
    const std::string name = entry.path().filename().string();
    if (name != "manifest.tsv")
      EXPECT_TRUE(listed.count(name)) << name << " is missing from " << manifest_path();
  }
}

}  // namespace
}  // namespace penmime
