// HID report descriptors and pen reports: the real Wacom Intuos Pro
// descriptors of ../shared/data/hid give the pen layout their README
// documents, hand-built reports decode to the pen state they encode, and
// corrupt descriptors or reports are refused with a reason.

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>

#include "penmime/tablet/hid_descriptor.h"
#include "penmime/tablet/pen_decoder.h"
#include "test_support.h"

namespace penmime::tablet {
namespace {

using Bytes = std::vector<uint8_t>;

std::string parse_error(const Bytes& bytes) {
  try {
    parse_hid_descriptor(bytes);
  } catch (const HidDescriptorError& e) {
    return e.what();
  }
  return "(parsed)";
}

// "1: 4, 16: 27" — the README's notation: report ID, bytes with the ID byte,
// by report ID.
std::string report_sizes(const HidDescriptor& d, HidReportType type) {
  std::vector<HidReportSize> reports = d.reports;
  std::sort(reports.begin(), reports.end(), [](const HidReportSize& a, const HidReportSize& b) {
    return a.report_id < b.report_id;
  });
  std::string out;
  for (const HidReportSize& r : reports) {
    if (r.type != type) continue;
    if (!out.empty()) out += ", ";
    out += std::to_string(r.report_id) + ": " + std::to_string(r.bytes_with_id(d.uses_report_ids));
  }
  return out;
}

// One row of the README's pen table.
struct ExpectedField {
  PenRole role;
  uint16_t usage;  // on page 0xFF0D
  uint32_t bit_offset, bit_size;
  int64_t logical_min, logical_max, physical_min, physical_max;
  uint32_t unit;
  int32_t unit_exponent;
};

struct WacomTablet {
  const char* file;
  int64_t x_logical, x_physical, y_logical, y_physical;  // maxima; minima are 0
  const char* input_reports;
  const char* feature_reports;
};

std::vector<ExpectedField> readme_pen_table(const WacomTablet& t) {
  return {
      {PenRole::tip, 0x42, 0, 1, 0, 1, 0, 0, 0, 0},
      {PenRole::barrel1, 0x44, 1, 1, 0, 1, 0, 0, 0, 0},
      {PenRole::barrel2, 0x5A, 2, 1, 0, 1, 0, 0, 0, 0},
      {PenRole::eraser, 0x45, 3, 1, 0, 1, 0, 0, 0, 0},
      {PenRole::invert, 0x3C, 4, 1, 0, 1, 0, 0, 0, 0},
      {PenRole::in_range, 0x32, 5, 1, 0, 1, 0, 0, 0, 0},
      {PenRole::x, 0x130, 8, 24, 0, t.x_logical, 0, t.x_physical, 0x11, -3},
      {PenRole::y, 0x131, 32, 24, 0, t.y_logical, 0, t.y_physical, 0x11, -3},
      // Pressure inherits Y's physical range (the descriptor's errata).
      {PenRole::pressure, 0x30, 56, 16, 0, 8191, 0, t.y_physical, 0, 0},
      {PenRole::tilt_x, 0x3D, 72, 8, -64, 63, -64, 63, 0x14, 0},
      {PenRole::tilt_y, 0x3E, 80, 8, -64, 63, -64, 63, 0x14, 0},
      {PenRole::twist, 0x41, 88, 16, -900, 899, -180, 179, 0x14, 0},
  };
}

// The README's "Whole descriptor" lists. The v150 firmware grows feature
// report 67 from 14 to 16 bytes; nothing else differs.
constexpr const char* kWacomInputs = "1: 4, 16: 27, 17: 9, 19: 9, 172: 192";
#define WACOM_FEATURES_BEFORE_67                                                                 \
  "2: 2, 3: 2, 4: 2, 7: 16, 12: 9, 13: 2, 18: 5, 20: 14, 21: 15, 22: 15, 49: 6, 50: 3, 51: 19, " \
  "52: 5, 53: 11, 54: 258, 64: 2, 65: 2, 66: 5, "
#define WACOM_FEATURES_AFTER_67                                                             \
  ", 68: 64, 69: 33, 96: 64, 97: 63, 98: 63, 100: 13, 204: 3, 208: 9, 209: 261, 210: 261, " \
  "211: 5, 212: 5, 213: 5, 214: 5, 215: 9, 216: 13, 217: 2561, 218: 1029, 219: 7, 220: 3, " \
  "221: 5, 222: 5, 223: 35, 224: 2, 225: 3, 226: 3, 227: 3, 228: 512"
constexpr const char* kWacomFeatures145 = WACOM_FEATURES_BEFORE_67 "67: 14" WACOM_FEATURES_AFTER_67;
constexpr const char* kWacomFeatures150 = WACOM_FEATURES_BEFORE_67 "67: 16" WACOM_FEATURES_AFTER_67;
constexpr const char* kPth460Features =
    "2: 2, 3: 2, 4: 2, 7: 16, 12: 9, 13: 2, 20: 14, 21: 15, 22: 15, 49: 6, 51: 19, 53: 11, 68: 5, "
    "69: 33, 96: 64, 97: 63, 98: 63, 101: 5, 102: 5, 103: 5, 104: 18, 111: 63, 203: 32, 204: 3, "
    "205: 3, 209: 261, 210: 261, 211: 5, 212: 5, 213: 5, 214: 5, 215: 9, 216: 13, 217: 2561, "
    "218: 1029, 219: 7, 220: 3, 221: 5, 222: 5, 223: 35, 224: 2, 225: 3, 226: 3, 227: 3, 228: 512";

const WacomTablet kWacomTablets[] = {
    {"hid/wacom_pth660_v145.rdesc", 44800, 22400, 29600, 14800, kWacomInputs, kWacomFeatures145},
    {"hid/wacom_pth660_v150.rdesc", 44800, 22400, 29600, 14800, kWacomInputs, kWacomFeatures150},
    {"hid/wacom_pth860_v145.rdesc", 62200, 31100, 43200, 21600, kWacomInputs, kWacomFeatures145},
    {"hid/wacom_pth860_v150.rdesc", 62200, 31100, 43200, 21600, kWacomInputs, kWacomFeatures150},
    {"hid/wacom_pth460_v105.rdesc", 31920, 15960, 19950, 9975, "16: 27, 17: 9, 19: 9, 172: 192",
     kPth460Features},
};

class WacomDescriptor : public testing::TestWithParam<WacomTablet> {};

TEST_P(WacomDescriptor, ReportSizesMatchTheReadme) {
  PENMIME_SHARED_OR_SKIP(path, "hid");
  const HidDescriptor d = parse_hid_descriptor(test::read_bytes(path + "/../" + GetParam().file));
  EXPECT_TRUE(d.uses_report_ids);
  EXPECT_EQ(report_sizes(d, HidReportType::input), GetParam().input_reports);
  EXPECT_EQ(report_sizes(d, HidReportType::feature), GetParam().feature_reports);
  EXPECT_EQ(report_sizes(d, HidReportType::output), "");
}

TEST_P(WacomDescriptor, EveryPenFieldSitsWhereTheReadmeSays) {
  PENMIME_SHARED_OR_SKIP(path, "hid");
  const PenDecoder pen =
      build_pen_decoder(parse_hid_descriptor(test::read_bytes(path + "/../" + GetParam().file)));
  ASSERT_EQ(pen.layouts.size(), 1u) << "one pen report";
  const PenLayout& layout = pen.layouts[0];
  EXPECT_EQ(layout.report_id, 16);
  EXPECT_EQ(layout.report_bytes, 27u);
  for (const ExpectedField& e : readme_pen_table(GetParam())) {
    SCOPED_TRACE(pen_role_name(e.role));
    ASSERT_TRUE(layout.has(e.role));
    const PenField& f = *layout.field(e.role);
    EXPECT_EQ(f.usage, hid_usage(0xFF0D, e.usage));
    EXPECT_EQ(f.report_id, 16);
    EXPECT_EQ(f.bit_offset, e.bit_offset);
    EXPECT_EQ(f.bit_size, e.bit_size);
    EXPECT_EQ(f.logical_min, e.logical_min);
    EXPECT_EQ(f.logical_max, e.logical_max);
    EXPECT_EQ(f.physical_min, e.physical_min);
    EXPECT_EQ(f.physical_max, e.physical_max);
    EXPECT_EQ(f.unit, e.unit);
    EXPECT_EQ(f.unit_exponent, e.unit_exponent);
    EXPECT_EQ(f.fallback, "") << "the descriptor's own range and unit suffice";
  }
}

TEST_P(WacomDescriptor, AllTabletsHave200CountsPerMm) {
  PENMIME_SHARED_OR_SKIP(path, "hid");
  const PenDecoder pen =
      build_pen_decoder(parse_hid_descriptor(test::read_bytes(path + "/../" + GetParam().file)));
  ASSERT_TRUE(pen.has_pen());
  const PenLayout& l = pen.layouts[0];
  EXPECT_DOUBLE_EQ(l.field(PenRole::x)->scale, 0.005);
  EXPECT_DOUBLE_EQ(l.field(PenRole::y)->scale, 0.005);
  // The active area in mm is half the logical maximum over 100.
  EXPECT_DOUBLE_EQ(l.field(PenRole::x)->physical(GetParam().x_logical),
                   double(GetParam().x_physical) / 100);
  EXPECT_DOUBLE_EQ(l.field(PenRole::y)->physical(GetParam().y_logical),
                   double(GetParam().y_physical) / 100);
}

INSTANTIATE_TEST_SUITE_P(Wacom, WacomDescriptor, testing::ValuesIn(kWacomTablets));

// A pen report of the Intuos Pro layout (report 16, 27 bytes).
struct WacomPen {
  bool tip = false, barrel1 = false, barrel2 = false, eraser = false, invert = false;
  bool in_range = true;
  uint32_t x = 0, y = 0;
  uint16_t pressure = 0;
  int8_t tilt_x = 0, tilt_y = 0;
  int16_t twist = 0;

  Bytes report() const {
    Bytes r(27, 0);
    r[0] = 0x10;
    r[1] = uint8_t(tip | barrel1 << 1 | barrel2 << 2 | eraser << 3 | invert << 4 | in_range << 5);
    for (int k = 0; k < 3; ++k) r[2 + k] = uint8_t(x >> 8 * k);
    for (int k = 0; k < 3; ++k) r[5 + k] = uint8_t(y >> 8 * k);
    r[8] = uint8_t(pressure);
    r[9] = uint8_t(pressure >> 8);
    r[10] = uint8_t(tilt_x);
    r[11] = uint8_t(tilt_y);
    r[12] = uint8_t(uint16_t(twist));
    r[13] = uint8_t(uint16_t(twist) >> 8);
    return r;
  }
};

PenDecoder pth660() {
  const std::string path = test::shared_data("hid/wacom_pth660_v145.rdesc");
  return build_pen_decoder(parse_hid_descriptor(test::read_bytes(path)));
}

TEST(WacomReport, DecodesPositionPressureTiltAndTwistInPhysicalUnits) {
  PENMIME_SHARED_OR_SKIP(path, "hid/wacom_pth660_v145.rdesc");
  WacomPen pen;
  pen.tip = pen.barrel1 = true;
  pen.x = 22400;  // the middle of 224 mm
  pen.y = 14801;  // 74.005 mm
  pen.pressure = 4096;
  pen.tilt_x = -30;
  pen.tilt_y = 45;
  pen.twist = -450;
  PenState s;
  std::string reason;
  ASSERT_EQ(decode_pen_report(pth660(), pen.report(), s, &reason), ReportStatus::pen) << reason;
  EXPECT_EQ(s.report_id, 16);
  EXPECT_DOUBLE_EQ(s[PenRole::x], 112.0);
  EXPECT_DOUBLE_EQ(s[PenRole::y], 74.005);
  EXPECT_DOUBLE_EQ(s[PenRole::pressure], 4096.0 / 8191.0);
  EXPECT_DOUBLE_EQ(s[PenRole::tilt_x], -30.0);
  EXPECT_DOUBLE_EQ(s[PenRole::tilt_y], 45.0);
  // -900..899 over -180..179 is 1799 counts for 359 degrees, not quite 5 per degree.
  EXPECT_NEAR(s[PenRole::twist], -90.0, 0.25);

  const PenSample sample = to_pen_sample(s, 1.25);
  EXPECT_EQ(sample.t, 1.25);
  EXPECT_FLOAT_EQ(sample.x, 112.0f);
  EXPECT_FLOAT_EQ(sample.y, 74.005f);
  EXPECT_FLOAT_EQ(sample.pressure, 4096.0f / 8191.0f);
  EXPECT_FLOAT_EQ(sample.tilt_x, -30.0f);
  EXPECT_FLOAT_EQ(sample.tilt_y, 45.0f);
  EXPECT_EQ(sample.buttons, 0b0011u) << "tip and barrel 1";
  EXPECT_TRUE(sample.in_range);
}

TEST(WacomReport, CornersOfTheActiveAreaAndFullPressure) {
  PENMIME_SHARED_OR_SKIP(path, "hid/wacom_pth660_v145.rdesc");
  WacomPen pen;
  pen.x = 44800;
  pen.y = 29600;
  pen.pressure = 8191;
  pen.tilt_x = 63;
  pen.tilt_y = -64;
  PenState s;
  ASSERT_EQ(decode_pen_report(pth660(), pen.report(), s), ReportStatus::pen);
  EXPECT_DOUBLE_EQ(s[PenRole::x], 224.0);
  EXPECT_DOUBLE_EQ(s[PenRole::y], 148.0);
  EXPECT_DOUBLE_EQ(s[PenRole::pressure], 1.0);
  EXPECT_DOUBLE_EQ(s[PenRole::tilt_x], 63.0);
  EXPECT_DOUBLE_EQ(s[PenRole::tilt_y], -64.0);
  pen.x = pen.y = pen.pressure = 0;
  ASSERT_EQ(decode_pen_report(pth660(), pen.report(), s), ReportStatus::pen);
  EXPECT_DOUBLE_EQ(s[PenRole::x], 0.0);
  EXPECT_DOUBLE_EQ(s[PenRole::y], 0.0);
  EXPECT_DOUBLE_EQ(s[PenRole::pressure], 0.0);
}

TEST(WacomReport, EraserEndAndLeavingProximityReachThePenSample) {
  PENMIME_SHARED_OR_SKIP(path, "hid/wacom_pth660_v145.rdesc");
  WacomPen hovering_eraser;
  hovering_eraser.invert = true;
  WacomPen erasing;
  erasing.invert = erasing.eraser = true;
  WacomPen second_button;
  second_button.barrel2 = true;
  WacomPen gone;
  gone.in_range = false;
  PenState s;
  ASSERT_EQ(decode_pen_report(pth660(), hovering_eraser.report(), s), ReportStatus::pen);
  EXPECT_EQ(to_pen_sample(s, 0).buttons, 0b1000u);
  ASSERT_EQ(decode_pen_report(pth660(), erasing.report(), s), ReportStatus::pen);
  EXPECT_EQ(to_pen_sample(s, 0).buttons, 0b1000u);
  ASSERT_EQ(decode_pen_report(pth660(), second_button.report(), s), ReportStatus::pen);
  EXPECT_EQ(to_pen_sample(s, 0).buttons, 0b0100u);
  ASSERT_EQ(decode_pen_report(pth660(), gone.report(), s), ReportStatus::pen);
  EXPECT_FALSE(to_pen_sample(s, 0).in_range);
}

TEST(WacomReport, ShortEmptyAndForeignReportsAreNotPenSamples) {
  PENMIME_SHARED_OR_SKIP(path, "hid/wacom_pth660_v145.rdesc");
  const PenDecoder decoder = pth660();
  Bytes report = WacomPen{}.report();
  PenState s;
  std::string reason;
  const Bytes cut(report.begin(), report.end() - 1);
  EXPECT_EQ(decode_pen_report(decoder, cut, s, &reason), ReportStatus::malformed);
  EXPECT_EQ(reason, "report 16: 26 bytes, expected 27");
  EXPECT_EQ(decode_pen_report(decoder, {}, s, &reason), ReportStatus::malformed);
  EXPECT_EQ(reason, "empty report");
  EXPECT_EQ(decode_pen_report(decoder, Bytes{0x10}, s), ReportStatus::malformed);
  const Bytes pad_report = {0x11, 0, 0, 0, 0, 0, 0, 0, 0};  // the ExpressKeys, report 17
  EXPECT_EQ(decode_pen_report(decoder, pad_report, s), ReportStatus::other);
  report.push_back(0xFF);  // trailing bytes beyond the layout are ignored
  EXPECT_EQ(decode_pen_report(decoder, report, s), ReportStatus::pen);
}

TEST(BitExtraction, FieldsStraddleBytesLeastSignificantBitFirst) {
  const Bytes p = {0xAB, 0xCD, 0xEF, 0x12, 0x34};
  EXPECT_EQ(extract_bits(p, 0, 8), 0xABu);
  EXPECT_EQ(extract_bits(p, 4, 12), 0xCDAu);
  EXPECT_EQ(extract_bits(p, 0, 1), 1u);
  EXPECT_EQ(extract_bits(p, 2, 1), 0u);
  EXPECT_EQ(extract_bits(p, 7, 3), 0b011u);
  EXPECT_EQ(extract_bits(p, 0, 32), 0x12EFCDABu);
  EXPECT_EQ(extract_bits(p, 4, 32), 0x412EFCDAu) << "32 bits over five bytes";
  EXPECT_EQ(extract_value(p, 4, 8, true), int8_t(0xDA));
  EXPECT_EQ(extract_value(p, 4, 8, false), 0xDA);
  EXPECT_EQ(extract_value(p, 8, 16, true), int16_t(0xEFCD));
  EXPECT_EQ(extract_value(p, 0, 32, true), int32_t(0x12EFCDAB));
  EXPECT_EQ(extract_value(Bytes{0xFF, 0xFF, 0xFF, 0xFF}, 0, 32, true), -1);
  EXPECT_EQ(extract_value(Bytes{0x04}, 0, 3, true), -4);
}

// A plain Digitizer-page pen without report IDs, as cheaper tablets send it:
// X/Y in inches with exponent -2, tilt without a unit.
const Bytes kInchPen = {
    0x05, 0x0D,                    // Usage Page (Digitizer)
    0x09, 0x02,                    // Usage (Pen)
    0xA1, 0x01,                    // Collection (Application)
    0x09, 0x20,                    //   Usage (Stylus)
    0xA1, 0x00,                    //   Collection (Physical)
    0x09, 0x42, 0x09, 0x44,        //     Usage (Tip Switch), Usage (Barrel Switch)
    0x09, 0x32,                    //     Usage (In Range)
    0x15, 0x00, 0x25, 0x01,        //     Logical 0..1
    0x75, 0x01, 0x95, 0x03,        //     3 x 1 bit
    0x81, 0x02,                    //     Input (Data, Variable)
    0x95, 0x05, 0x81, 0x03,        //     5 bits of padding
    0x05, 0x01, 0x09, 0x30,        //     Usage Page (Generic Desktop), Usage (X)
    0x65, 0x13, 0x55, 0x0E,        //     Unit (inch), Unit Exponent (-2)
    0x35, 0x00, 0x46, 0xE8, 0x03,  // Physical 0..1000 (10 in)
    0x26, 0xA0, 0x0F,              //     Logical Maximum (4000)
    0x75, 0x10, 0x95, 0x01,        //     1 x 16 bits
    0x81, 0x02,                    //     Input
    0x09, 0x31,                    //     Usage (Y)
    0x46, 0x70, 0x03,              //     Physical Maximum (880: 8.8 in)
    0x26, 0x70, 0x0D,              //     Logical Maximum (3440)
    0x81, 0x02,                    //     Input
    0x05, 0x0D, 0x09, 0x30,        //     Usage Page (Digitizer), Usage (Tip Pressure)
    0x26, 0xFF, 0x07,              //     Logical Maximum (2047), physical inherited from Y
    0x81, 0x02,                    //     Input
    0x09, 0x3D, 0x09, 0x3E,        //     Usage (X Tilt), Usage (Y Tilt)
    0x65, 0x00, 0x55, 0x00,        //     no unit
    0x45, 0x00,                    //     Physical Maximum (0)
    0x15, 0xC4, 0x25, 0x3C,        //     Logical -60..60
    0x75, 0x08, 0x95, 0x02,        //     2 x 8 bits
    0x81, 0x02,                    //     Input
    0xC0, 0xC0,                    //   End Collection, End Collection
};

TEST(DigitizerPen, WithoutReportIdsInInches) {
  const PenDecoder pen = build_pen_decoder(parse_hid_descriptor(kInchPen));
  ASSERT_EQ(pen.layouts.size(), 1u);
  EXPECT_FALSE(pen.uses_report_ids);
  const PenLayout& l = pen.layouts[0];
  EXPECT_EQ(l.report_bytes, 9u);
  EXPECT_FALSE(l.has(PenRole::twist));
  EXPECT_FALSE(l.has(PenRole::eraser));
  EXPECT_EQ(l.field(PenRole::x)->fallback, "");
  EXPECT_EQ(l.field(PenRole::tilt_x)->fallback,
            "no physical range or rotation unit: logical values taken as degrees");
  // tip, X 2000, Y 1720, pressure 2047, tilt -60 / 12
  const Bytes report = {0x01, 0xD0, 0x07, 0xB8, 0x06, 0xFF, 0x07, 0xC4, 0x0C};
  PenState s;
  ASSERT_EQ(decode_pen_report(pen, report, s), ReportStatus::pen);
  EXPECT_DOUBLE_EQ(s[PenRole::x], 127.0);   // 5 in
  EXPECT_DOUBLE_EQ(s[PenRole::y], 111.76);  // 4.4 in
  EXPECT_DOUBLE_EQ(s[PenRole::pressure], 1.0);
  EXPECT_DOUBLE_EQ(s[PenRole::tilt_x], -60.0);
  EXPECT_DOUBLE_EQ(s[PenRole::tilt_y], 12.0);
  const PenSample sample = to_pen_sample(s, 0);
  EXPECT_EQ(sample.buttons, 1u);
  EXPECT_FALSE(sample.in_range) << "the in-range bit was 0";
}

TEST(DigitizerPen, AxesWithoutPhysicalRangeFallBackTo5080LinesPerInch) {
  // Logical 0..30000 on X and Y, no physical range, no unit, no in-range bit.
  const Bytes d = {0x05, 0x0D, 0x09, 0x02, 0xA1, 0x01, 0x05, 0x01, 0x09, 0x30, 0x09, 0x31,
                   0x15, 0x00, 0x26, 0x30, 0x75, 0x75, 0x10, 0x95, 0x02, 0x81, 0x02, 0xC0};
  const PenDecoder pen = build_pen_decoder(parse_hid_descriptor(d));
  ASSERT_EQ(pen.layouts.size(), 1u);
  const PenField& x = *pen.layouts[0].field(PenRole::x);
  EXPECT_EQ(x.fallback, "no physical range or length unit: 200 counts per mm (5080 lpi) assumed");
  PenState s;
  ASSERT_EQ(decode_pen_report(pen, Bytes{0x10, 0x27, 0x20, 0x4E}, s), ReportStatus::pen);
  EXPECT_DOUBLE_EQ(s[PenRole::x], 50.0);   // 10000 counts
  EXPECT_DOUBLE_EQ(s[PenRole::y], 100.0);  // 20000 counts
  EXPECT_TRUE(to_pen_sample(s, 0).in_range) << "a pen without in-range reports only when near";
}

TEST(DigitizerPen, OneAxisWithoutPhysicalRangeBorrowsTheOther) {
  // X: logical 0..10000 over physical 0..50 in cm with exponent -1 (mm); Y: no range.
  const Bytes d = {0x05, 0x0D, 0x09, 0x02, 0xA1, 0x01, 0x05, 0x01, 0x09, 0x30, 0x65, 0x11, 0x55,
                   0x0F, 0x35, 0x00, 0x45, 0x32, 0x15, 0x00, 0x26, 0x10, 0x27, 0x75, 0x10, 0x95,
                   0x01, 0x81, 0x02, 0x09, 0x31, 0x65, 0x00, 0x45, 0x00, 0x81, 0x02, 0xC0};
  const PenDecoder pen = build_pen_decoder(parse_hid_descriptor(d));
  ASSERT_EQ(pen.layouts.size(), 1u);
  EXPECT_DOUBLE_EQ(pen.layouts[0].field(PenRole::x)->scale, 0.005);
  EXPECT_DOUBLE_EQ(pen.layouts[0].field(PenRole::y)->scale, 0.005);
  EXPECT_EQ(pen.layouts[0].field(PenRole::y)->fallback,
            "no physical range or length unit: X's resolution used");
}

TEST(DigitizerPen, TouchAndMouseCollectionsAreNotPens) {
  // Generic Desktop Mouse with X/Y, and a Digitizer Finger with X/Y.
  const Bytes mouse = {0x05, 0x01, 0x09, 0x02, 0xA1, 0x01, 0x09, 0x30, 0x09, 0x31, 0x15,
                       0x81, 0x25, 0x7F, 0x75, 0x08, 0x95, 0x02, 0x81, 0x06, 0xC0};
  const Bytes finger = {0x05, 0x0D, 0x09, 0x04, 0xA1, 0x01, 0x09, 0x22, 0xA1,
                        0x02, 0x05, 0x01, 0x09, 0x30, 0x09, 0x31, 0x26, 0xFF,
                        0x0F, 0x75, 0x10, 0x95, 0x02, 0x81, 0x02, 0xC0, 0xC0};
  EXPECT_FALSE(build_pen_decoder(parse_hid_descriptor(mouse)).has_pen());
  EXPECT_FALSE(build_pen_decoder(parse_hid_descriptor(finger)).has_pen());
}

TEST(HidDescriptor, PushAndPopRestoreTheGlobalState) {
  const Bytes d = {0x05, 0x0D, 0x09, 0x02, 0xA1, 0x01,  // Digitizer Pen application
                   0x05, 0x01, 0x15, 0x00, 0x26, 0xFF, 0x0F, 0x75, 0x10, 0x95, 0x01,
                   0xA4,                    // Push
                   0x75, 0x04, 0x95, 0x02,  // 2 x 4 bits
                   0x81, 0x03,              // constant
                   0xB4,                    // Pop: back to 1 x 16 bits
                   0x09, 0x30, 0x81, 0x02, 0x09, 0x31, 0x81, 0x02, 0xC0};
  const HidDescriptor parsed = parse_hid_descriptor(d);
  ASSERT_EQ(parsed.fields.size(), 3u);
  EXPECT_EQ(parsed.fields[1].report_size, 16u);
  EXPECT_EQ(parsed.fields[1].bit_offset, 8u);
  EXPECT_EQ(parsed.fields[2].bit_offset, 24u);
  EXPECT_EQ(parsed.report_bits(HidReportType::input, 0), 40u);
}

TEST(HidDescriptor, UsageRangesLongItemsAndExtendedUsages) {
  const Bytes d = {
      0x05, 0x09, 0x19, 0x01, 0x29, 0x03,  // Buttons 1..3
      0x0B, 0x30, 0x00, 0x01, 0x00,        // Usage (Generic Desktop X) as a 4-byte item
      0xFE, 0x02, 0x10, 0xAA, 0xBB,        // a long item: skipped
      0x15, 0x00, 0x25, 0x01, 0x75, 0x01, 0x95, 0x04, 0x81, 0x02,
  };
  const HidDescriptor parsed = parse_hid_descriptor(d);
  ASSERT_EQ(parsed.fields.size(), 1u);
  EXPECT_EQ(parsed.fields[0].usages, (std::vector<uint32_t>{0x90001, 0x90002, 0x90003, 0x10030}));
}

TEST(HidDescriptor, MaximumIsUnsignedWhenTheMinimumIsNot) {
  // Logical 0..0xFFFF written as a 2-byte maximum: 65535, not -1.
  const Bytes d = {0x05, 0x01, 0x09, 0x30, 0x15, 0x00, 0x26, 0xFF, 0xFF, 0x75,
                   0x10, 0x95, 0x01, 0x81, 0x02, 0x15, 0xFF, 0x81, 0x02};
  const HidDescriptor parsed = parse_hid_descriptor(d);
  EXPECT_EQ(parsed.fields[0].logical_max, 65535);
  EXPECT_EQ(parsed.fields[1].logical_min, -1);
  EXPECT_EQ(parsed.fields[1].logical_max, -1) << "signed once the minimum is negative";
}

struct Malformed {
  const char* what;
  Bytes bytes;
  const char* message;
};

const Malformed kMalformed[] = {
    {"empty", {}, "descriptor: empty"},
    {"truncated short item",
     {0x05, 0x0D, 0x26, 0xFF},
     "descriptor: byte 2: truncated item 0x26: 2 data bytes, 1 left"},
    {"truncated 4-byte item",
     {0x17, 0x00, 0x00},
     "descriptor: byte 0: truncated item 0x17: 4 data bytes, 2 left"},
    {"truncated long item",
     {0xFE, 0x05, 0x10, 0x00},
     "descriptor: byte 0: truncated long item: 5 data bytes, 1 left"},
    {"truncated long item header",
     {0x05, 0x01, 0xFE},
     "descriptor: byte 2: truncated long item header"},
    {"collection underflow",
     {0x05, 0x01, 0x09, 0x02, 0xA1, 0x01, 0xC0, 0xC0},
     "descriptor: byte 7: End Collection without a Collection"},
    {"collection never closed",
     {0x05, 0x0D, 0x09, 0x02, 0xA1, 0x01, 0xA1, 0x00, 0xC0},
     "descriptor: byte 9: 1 collection(s) not closed; the innermost opens at byte 4"},
    {"pop without push", {0x05, 0x01, 0xA4, 0xB4, 0xB4}, "descriptor: byte 4: Pop without a Push"},
    {"absurd report size",
     {0x76, 0x00, 0x10},
     "descriptor: byte 0: Report Size 4096 bits is absurd (limit 256)"},
    {"absurd report count",
     {0x97, 0x00, 0x00, 0x01, 0x00},
     "descriptor: byte 0: Report Count 65536 is absurd (limit 12288)"},
    {"report too long",
     {0x76, 0x00, 0x01, 0x96, 0x00, 0x30, 0x81, 0x03},
     "descriptor: byte 6: input report 0 grows past 16384 bytes"},
    {"report ID 0", {0x85, 0x00}, "descriptor: byte 0: Report ID 0 is outside 1..255"},
    {"usage maximum alone",
     {0x05, 0x09, 0x29, 0x03},
     "descriptor: byte 2: Usage Maximum without a Usage Minimum"},
    {"usage range backwards",
     {0x05, 0x09, 0x19, 0x05, 0x29, 0x03},
     "descriptor: byte 4: Usage Maximum is below Usage Minimum"},
    {"logical range backwards",
     {0x15, 0x05, 0x25, 0x01, 0x75, 0x08, 0x95, 0x01, 0x81, 0x02},
     "descriptor: byte 8: Logical Maximum 1 is below Logical Minimum 5"},
    {"reserved item type",
     {0x05, 0x01, 0x0C},
     "descriptor: byte 2: reserved item type in prefix 0xC"},
    {"unknown main item", {0xD0}, "descriptor: byte 0: unknown main item tag 0xD"},
    {"unknown global item", {0xC4, 0x00}, "descriptor: byte 0: unknown global item tag 0xC"},
};

class MalformedDescriptor : public testing::TestWithParam<Malformed> {};

TEST_P(MalformedDescriptor, IsRejectedWithTheOffendingByte) {
  EXPECT_EQ(parse_error(GetParam().bytes), GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(Descriptors, MalformedDescriptor, testing::ValuesIn(kMalformed),
                         [](const testing::TestParamInfo<Malformed>& info) {
                           std::string name = info.param.what;
                           for (char& c : name)
                             if (!isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

TEST(HidDescriptor, TruncatedRealDescriptorsFailCleanlyOrLackThePen) {
  PENMIME_SHARED_OR_SKIP(path, "hid/wacom_pth660_v145.rdesc");
  const Bytes whole = test::read_bytes(path);
  constexpr size_t kStylusCollectionEnd = 0x105;  // README: 0x104 C0
  int rejected = 0;
  for (size_t n = 1; n < whole.size(); ++n) {
    const Bytes cut(whole.begin(), whole.begin() + n);
    try {
      const PenDecoder pen = build_pen_decoder(parse_hid_descriptor(cut));
      EXPECT_TRUE(!pen.has_pen() || n >= kStylusCollectionEnd) << n;
    } catch (const HidDescriptorError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("descriptor: byte ", 0), 0u) << e.what();
      ++rejected;
    }
  }
  EXPECT_GT(rejected, int(whole.size()) * 9 / 10) << "most cuts leave a collection open";
}

// Report Size 1, Report Count 1, then `item` `times` times.
Bytes repeated_after_one_bit_fields(const Bytes& item, int times) {
  Bytes d = {0x75, 0x01, 0x95, 0x01};
  for (int k = 0; k < times; ++k) d.insert(d.end(), item.begin(), item.end());
  return d;
}

// Seven bytes (Usage Minimum 0, Usage Maximum 0x2FFF, Input) name 12,288
// usages: a descriptor may not name more than kHidMaxDescriptorUsages in all.
TEST(HidDescriptor, BoundsTheUsagesOfTheWholeDescriptor) {
  const Bytes triple = {0x19, 0x00, 0x2A, 0xFF, 0x2F, 0x81, 0x02};
  EXPECT_EQ(parse_hid_descriptor(repeated_after_one_bit_fields(triple, 5)).fields.size(), 5u);
  EXPECT_EQ(parse_error(repeated_after_one_bit_fields(triple, 6)),
            "descriptor: byte 41: more than 65536 usages in the descriptor");
}

TEST(HidDescriptor, BoundsTheFieldsOfTheWholeDescriptor) {
  const Bytes input = {0x81, 0x02};
  EXPECT_EQ(parse_hid_descriptor(repeated_after_one_bit_fields(input, 65536)).fields.size(),
            65536u);
  EXPECT_EQ(parse_error(repeated_after_one_bit_fields(input, 65537)),
            "descriptor: byte 131076: more than 65536 fields in the descriptor");
}

// Random corruption must end in a parse error or a decoder that never reads
// past a report (checked under the sanitizer build).
TEST(HidDescriptor, CorruptedDescriptorsNeverCrashTheParserOrDecoder) {
  PENMIME_SHARED_OR_SKIP(path, "hid/wacom_pth860_v145.rdesc");
  const Bytes whole = test::read_bytes(path);
  std::mt19937 random(6);
  int parsed = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    Bytes d = whole;
    for (int k = 0; k < 4; ++k) d[random() % d.size()] = uint8_t(random());
    try {
      const PenDecoder pen = build_pen_decoder(parse_hid_descriptor(d));
      ++parsed;
      for (const PenLayout& l : pen.layouts) {
        Bytes report(random() % (l.report_bytes + 2));
        for (uint8_t& b : report) b = uint8_t(random());
        if (!report.empty()) report[0] = l.report_id;
        PenState s;
        decode_pen_report(pen, report, s);
      }
    } catch (const HidDescriptorError&) {
    }
  }
  EXPECT_GT(parsed, 0);
}

}  // namespace
}  // namespace penmime::tablet
