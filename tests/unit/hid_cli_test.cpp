// `penmime tablet ...` as a user runs it: decode shows the pen layout of a
// descriptor and what a report means; list and record behave on a machine
// without a tablet.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace penmime {
namespace {

using nlohmann::json;
using test::run_penmime;

std::string shell_quoted(const std::string& s) {
  return "'" + s + "'";
}

TEST(TabletCli, DecodePrintsEveryPenFieldAndTheDecodedReport) {
  PENMIME_SHARED_OR_SKIP(path, "hid/wacom_pth660_v145.rdesc");
  // In range, tip and barrel; X 22400, Y 14801, pressure 8191, tilt -30/45.
  std::string hex = "10:23:80:57:00:D1:39:00:FF:1F:E2:2D";
  for (int k = 0; k < 15; ++k) hex += ":00";
  const auto r = run_penmime("tablet decode " + shell_quoted(path) + " --json --report " + hex);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["pens"].size(), 1u);
  const json& pen = j["pens"][0];
  EXPECT_EQ(pen["report_id"], 16);
  EXPECT_EQ(pen["report_bytes"], 27);
  const json& can = pen["capabilities"];
  EXPECT_DOUBLE_EQ(can["width_mm"].get<double>(), 224.0);
  EXPECT_DOUBLE_EQ(can["height_mm"].get<double>(), 148.0);
  EXPECT_EQ(can["pressure_levels"], 8192);
  EXPECT_EQ(can["tilt"], true);
  EXPECT_EQ(can["switches"],
            json::parse(R"(["in_range","tip","barrel1","barrel2","eraser","invert"])"));
  std::vector<std::string> names;
  for (const json& f : pen["fields"]) names.push_back(f["name"]);
  EXPECT_EQ(names,
            (std::vector<std::string>{"x", "y", "pressure", "tilt_x", "tilt_y", "twist", "in_range",
                                      "tip", "barrel1", "barrel2", "eraser", "invert"}));
  const json& x = pen["fields"][0];
  EXPECT_EQ(x["usage_page"], 0xFF0D);
  EXPECT_EQ(x["usage"], 0x130);
  EXPECT_EQ(x["bit_offset"], 8);
  EXPECT_EQ(x["bit_size"], 24);
  EXPECT_EQ(x["logical_max"], 44800);
  EXPECT_EQ(x["physical_max"], 22400);
  EXPECT_EQ(x["unit"], "cm");
  EXPECT_EQ(x["unit_exponent"], -3);
  const json& v = j["report"]["values"];
  EXPECT_DOUBLE_EQ(v["x"].get<double>(), 112.0);
  EXPECT_DOUBLE_EQ(v["y"].get<double>(), 74.005);
  EXPECT_DOUBLE_EQ(v["pressure"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(v["tilt_x"].get<double>(), -30.0);
  EXPECT_DOUBLE_EQ(v["tilt_y"].get<double>(), 45.0);
  EXPECT_EQ(v["tip"], true);
  EXPECT_EQ(v["barrel1"], true);
  EXPECT_EQ(v["eraser"], false);
  EXPECT_EQ(j["report"]["sample"]["buttons"], 3);
}

TEST(TabletCli, DecodeRefusesBadInputWithOneLine) {
  PENMIME_SHARED_OR_SKIP(path, "hid/wacom_pth660_v145.rdesc");
  const auto short_report = run_penmime("tablet decode " + shell_quoted(path) + " --report 1023");
  EXPECT_EQ(short_report.exit_code, 2);
  EXPECT_EQ(short_report.err, "penmime: --report: report 16: 2 bytes, expected 27\n");
  const auto not_hex = run_penmime("tablet decode " + shell_quoted(path) + " --report 10zz");
  EXPECT_EQ(not_hex.exit_code, 2);
  EXPECT_EQ(not_hex.err, "penmime: --report: 'z' is not a hex digit\n");
  const auto pad =
      run_penmime("tablet decode " + shell_quoted(path) + " --report 110000000000000000");
  EXPECT_EQ(pad.exit_code, 2);
  EXPECT_EQ(pad.err, "penmime: --report: report 17 is not a pen report (pen reports: 16)\n");

  const auto dir =
      std::filesystem::temp_directory_path() / ("penmime-hid-cli-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto cut = dir / "cut.rdesc";
  std::ofstream(cut, std::ios::binary).write("\x05\x0D\x09\x02\xA1\x01", 6);
  const auto broken = run_penmime("tablet decode " + shell_quoted(cut.string()));
  EXPECT_EQ(broken.exit_code, 2);
  EXPECT_EQ(broken.err, "penmime: " + cut.string() +
                            ": descriptor: byte 6: 1 collection(s) not closed; the innermost "
                            "opens at byte 4\n");
  const auto mouse = dir / "mouse.rdesc";
  std::ofstream(mouse, std::ios::binary)
      .write("\x05\x01\x09\x02\xA1\x01\x09\x30\x09\x31\x15\x81\x25\x7F\x75\x08\x95\x02\x81\x06\xC0",
             21);
  const auto no_pen = run_penmime("tablet decode " + shell_quoted(mouse.string()));
  EXPECT_EQ(no_pen.exit_code, 2);
  EXPECT_EQ(no_pen.err, "penmime: " + mouse.string() +
                            ": no pen: no X and Y in a Digitizer Pen or Stylus collection\n");
  std::filesystem::remove_all(dir);
}

TEST(TabletCli, ListAndRecordWithoutATablet) {
  const auto list = run_penmime("tablet list --json");
  ASSERT_EQ(list.exit_code, 0) << list.err;
  const json j = json::parse(list.out);
  if (!j["tablets"].empty()) GTEST_SKIP() << "a tablet is attached";
  const auto text = run_penmime("tablet list");
  EXPECT_EQ(text.exit_code, 0);
  EXPECT_EQ(text.out.rfind("no tablet found", 0), 0u) << text.out;

  const auto out = std::filesystem::temp_directory_path() /
                   ("penmime-hid-cli-" + std::to_string(::getpid()) + ".pen.csv");
  const auto record =
      run_penmime("tablet record -o " + shell_quoted(out.string()) + " --seconds 1");
  EXPECT_EQ(record.exit_code, 1);
  EXPECT_EQ(record.err, "penmime: no usable tablet found (see penmime tablet list)\n");
  EXPECT_FALSE(std::filesystem::exists(out)) << "nothing written";
}

// CLI::PositiveNumber let NaN through to "no usable tablet found" (exit 1)
// (adversarial pass 5, C19): the argument is refused first.
TEST(TabletCli, RecordRefusesSecondsThatAreNotAPositiveNumber) {
  const auto out = std::filesystem::temp_directory_path() /
                   ("penmime-hid-cli-seconds-" + std::to_string(::getpid()) + ".pen.csv");
  for (const char* seconds : {"nan", "-nan", "inf", "0", "-1"}) {
    const auto r =
        run_penmime("tablet record -o " + shell_quoted(out.string()) + " --seconds " + seconds);
    test::expect_refused(r, "expected a number of seconds above 0", seconds);
    EXPECT_FALSE(std::filesystem::exists(out)) << seconds;
  }
}

}  // namespace
}  // namespace penmime
