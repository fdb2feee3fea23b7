#pragma once
// The pen part of a HID device: which bits of which input report carry X, Y,
// pressure, tilt and the switches, and how to turn them into millimetres,
// degrees and 0..1 (DESIGN §2, §7 "Devices").
//
// A field belongs to the pen when one of its enclosing collections is a
// Digitizer (page 0x0D) Pen 0x02, Light Pen 0x03 or Stylus 0x20. Wacom's
// vendor page 0xFF0D mirrors the Digitizer page the way Linux hid-wacom reads
// it: 0xFF0D:00xx is Digitizer 0x00xx and 0xFF0D:01xx is Generic Desktop
// 0x00xx (so 0x130/0x131 are X/Y).
//
// Physical units and the fallbacks for descriptors that lack them:
// - X, Y: physical range and a length unit (cm or inch with its exponent) give
//   mm. Without them an axis takes the other axis's resolution, and when
//   neither has one, 200 counts per mm (5080 lines per inch, what Wacom,
//   Huion and XP-Pen tablets use). PenField::fallback says which was used.
// - Pressure: always the logical range mapped to 0..1. Real descriptors leave
//   its physical range unset, so it inherits Y's (Wacom's "Errata: Missing
//   Physical Max/Min"); it is ignored.
// - Tilt: physical range with a rotation unit (degrees or radians). Without
//   them the logical values are taken as degrees.
// - Twist: like tilt; without them the logical range is taken as one turn
//   centred on 0.
// - Switches: any non-zero value is "on".

#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "penmime/pen_sample.h"
#include "penmime/tablet/hid_descriptor.h"

namespace penmime::tablet {

enum class PenRole {
  x,
  y,
  pressure,
  tilt_x,
  tilt_y,
  twist,
  in_range,
  tip,
  barrel1,
  barrel2,
  eraser,
  invert,
};
constexpr int kPenRoleCount = 12;
const char* pen_role_name(PenRole role);  // "x", "tilt_x", "barrel1", ...
bool is_pen_switch(PenRole role);

// One pen value inside a report.
struct PenField {
  PenRole role = PenRole::x;
  uint32_t usage = 0;  // as declared, page << 16 | id (e.g. 0xFF0D0130)
  uint8_t report_id = 0;
  uint32_t bit_offset = 0;  // from the start of the report, after the report-ID byte
  uint32_t bit_size = 0;    // 1..32
  int64_t logical_min = 0, logical_max = 0;
  int64_t physical_min = 0, physical_max = 0;
  uint32_t unit = 0;
  int32_t unit_exponent = 0;
  // Physical value = offset + scale * raw, in mm, degrees or 0..1.
  double scale = 1, offset = 0;
  std::string fallback;  // empty when the descriptor's own range and unit were used

  bool is_signed() const { return logical_min < 0; }
  double physical(int64_t raw) const { return offset + scale * double(raw); }
};

// One input report that carries a pen.
struct PenLayout {
  uint8_t report_id = 0;
  uint32_t report_bytes = 0;  // as it arrives, with the report-ID byte if the device uses IDs
  std::array<std::optional<PenField>, kPenRoleCount> fields;

  const std::optional<PenField>& field(PenRole role) const { return fields[int(role)]; }
  bool has(PenRole role) const { return fields[int(role)].has_value(); }
};

struct PenDecoder {
  bool uses_report_ids = false;
  std::vector<PenLayout> layouts;  // empty: the device has no pen

  bool has_pen() const { return !layouts.empty(); }
};

// Every input report with pen X and Y in a pen collection.
PenDecoder build_pen_decoder(const HidDescriptor& descriptor);

// A decoded pen report: the physical value of each role the layout has.
struct PenState {
  uint8_t report_id = 0;
  std::array<double, kPenRoleCount> value{};
  std::array<bool, kPenRoleCount> present{};

  double operator[](PenRole role) const { return value[int(role)]; }
};

enum class ReportStatus {
  pen,        // decoded into the PenState
  other,      // a well-formed report of another kind (pad, battery, ...)
  malformed,  // empty, or shorter than its layout; *reason says how
};

// Decodes one report as hidapi delivers it (the report-ID byte first when the
// device uses report IDs). Never reads past report.end(); extra trailing
// bytes are ignored.
ReportStatus decode_pen_report(const PenDecoder& decoder, std::span<const uint8_t> report,
                               PenState& out, std::string* reason = nullptr);

// The pen sample of a decoded state (DESIGN §2): tip, barrels and eraser (or
// invert) become buttons bits 0..3; a pen without an in-range field is in
// range whenever it reports; tilt is clamped to ±90°, pressure to 0..1.
PenSample to_pen_sample(const PenState& state, double t);

// `bit_size` bits (1..32) starting `bit_offset` bits into `payload`, least
// significant bit first. The caller guarantees they lie inside the payload.
uint32_t extract_bits(std::span<const uint8_t> payload, uint32_t bit_offset, uint32_t bit_size);
// The same, sign-extended when `is_signed`.
int64_t extract_value(std::span<const uint8_t> payload, uint32_t bit_offset, uint32_t bit_size,
                      bool is_signed);

}  // namespace penmime::tablet
