#include "penmime/tablet/pen_decoder.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace penmime::tablet {
namespace {

constexpr uint16_t kGenericDesktopPage = 0x01;
constexpr uint16_t kDigitizerPage = 0x0D;
constexpr uint16_t kWacomDigitizerPage = 0xFF0D;

// 5080 lines per inch: what Wacom, Huion and XP-Pen pens report.
constexpr double kFallbackMmPerCount = 25.4 / 5080;

// Wacom's vendor page read as the standard pages it mirrors (hid-wacom's
// wacom_equivalent_usage); other usages are returned unchanged.
uint32_t equivalent_usage(uint32_t usage) {
  if (hid_usage_page(usage) != kWacomDigitizerPage) return usage;
  const uint16_t id = hid_usage_id(usage);
  if (id >> 8 == 0x00) return hid_usage(kDigitizerPage, id & 0xFF);
  if (id >> 8 == 0x01) return hid_usage(kGenericDesktopPage, id & 0xFF);
  return usage;
}

std::optional<PenRole> pen_role(uint32_t usage) {
  const uint32_t u = equivalent_usage(usage);
  switch (u) {
    case hid_usage(kGenericDesktopPage, 0x30):
      return PenRole::x;
    case hid_usage(kGenericDesktopPage, 0x31):
      return PenRole::y;
    case hid_usage(kDigitizerPage, 0x30):
      return PenRole::pressure;
    case hid_usage(kDigitizerPage, 0x3D):
      return PenRole::tilt_x;
    case hid_usage(kDigitizerPage, 0x3E):
      return PenRole::tilt_y;
    case hid_usage(kDigitizerPage, 0x41):
      return PenRole::twist;
    case hid_usage(kDigitizerPage, 0x32):
      return PenRole::in_range;
    case hid_usage(kDigitizerPage, 0x42):
      return PenRole::tip;
    case hid_usage(kDigitizerPage, 0x44):
      return PenRole::barrel1;
    case hid_usage(kDigitizerPage, 0x5A):
      return PenRole::barrel2;
    case hid_usage(kDigitizerPage, 0x45):
      return PenRole::eraser;
    case hid_usage(kDigitizerPage, 0x3C):
      return PenRole::invert;
    default:
      return std::nullopt;
  }
}

bool is_pen_collection(uint32_t usage) {
  const uint32_t u = equivalent_usage(usage);
  return u == hid_usage(kDigitizerPage, 0x02)      // Pen
         || u == hid_usage(kDigitizerPage, 0x03)   // Light Pen
         || u == hid_usage(kDigitizerPage, 0x20);  // Stylus
}

bool in_pen_collection(const HidDescriptor& d, int collection) {
  for (int c = collection; c >= 0; c = d.collections[c].parent)
    if (is_pen_collection(d.collections[c].usage)) return true;
  return false;
}

// Unit nibbles (HID 1.11 §6.2.2.7): system, then the exponent of length.
// Only a pure length or pure angle (length^1, nothing else) qualifies.
enum UnitSystem : uint32_t {
  kSiLinear = 1,
  kSiRotation = 2,
  kEnglishLinear = 3,
  kEnglishRotation = 4
};

bool is_first_power_of_length(uint32_t unit) {
  return (unit >> 4) == 1;
}

// Millimetres per physical unit, 0 when the unit is not a length.
double mm_per_unit(uint32_t unit, int32_t exponent) {
  if (!is_first_power_of_length(unit)) return 0;
  const double base = (unit & 0xF) == kSiLinear ? 10.0 : (unit & 0xF) == kEnglishLinear ? 25.4 : 0;
  return base * std::pow(10.0, exponent);
}

// Degrees per physical unit, 0 when the unit is not an angle.
double degrees_per_unit(uint32_t unit, int32_t exponent) {
  if (!is_first_power_of_length(unit)) return 0;
  const double base = (unit & 0xF) == kSiRotation        ? 180.0 / std::numbers::pi
                      : (unit & 0xF) == kEnglishRotation ? 1.0
                                                         : 0;
  return base * std::pow(10.0, exponent);
}

// Maps the logical range linearly onto the physical range times `per_unit`;
// false when the descriptor gives no usable range or unit.
bool scale_by_physical_range(PenField& f, double per_unit) {
  if (per_unit == 0 || f.physical_max <= f.physical_min || f.logical_max <= f.logical_min)
    return false;
  f.scale =
      double(f.physical_max - f.physical_min) / double(f.logical_max - f.logical_min) * per_unit;
  f.offset = double(f.physical_min) * per_unit - double(f.logical_min) * f.scale;
  return true;
}

void scale_with_counts_per_mm(PenField& f, double mm_per_count, const std::string& why) {
  f.scale = mm_per_count;
  f.offset = -double(f.logical_min) * mm_per_count;
  f.fallback = why;
}

void scale_position(PenLayout& layout) {
  std::optional<PenField>& x = layout.fields[int(PenRole::x)];
  std::optional<PenField>& y = layout.fields[int(PenRole::y)];
  const bool x_ok = scale_by_physical_range(*x, mm_per_unit(x->unit, x->unit_exponent));
  const bool y_ok = scale_by_physical_range(*y, mm_per_unit(y->unit, y->unit_exponent));
  const char* kNone = "no physical range or length unit";
  if (x_ok && !y_ok)
    scale_with_counts_per_mm(*y, x->scale, std::string(kNone) + ": X's resolution used");
  if (y_ok && !x_ok)
    scale_with_counts_per_mm(*x, y->scale, std::string(kNone) + ": Y's resolution used");
  if (!x_ok && !y_ok) {
    const std::string why = std::string(kNone) + ": 200 counts per mm (5080 lpi) assumed";
    scale_with_counts_per_mm(*x, kFallbackMmPerCount, why);
    scale_with_counts_per_mm(*y, kFallbackMmPerCount, why);
  }
}

void scale_angle(PenField& f) {
  if (scale_by_physical_range(f, degrees_per_unit(f.unit, f.unit_exponent))) return;
  if (f.role == PenRole::twist) {
    f.scale = 360.0 / double(f.logical_max - f.logical_min + 1);
    f.offset = -180.0 - double(f.logical_min) * f.scale;
    f.fallback = "no physical range or rotation unit: logical range taken as one turn";
  } else {
    f.scale = 1;
    f.offset = 0;
    f.fallback = "no physical range or rotation unit: logical values taken as degrees";
  }
}

void scale_field(PenField& f) {
  switch (f.role) {
    case PenRole::pressure:
      f.scale = 1.0 / double(f.logical_max - f.logical_min);
      f.offset = -double(f.logical_min) * f.scale;
      break;
    case PenRole::tilt_x:
    case PenRole::tilt_y:
    case PenRole::twist:
      scale_angle(f);
      break;
    default:
      break;  // X/Y need both axes (scale_position); switches are on/off
  }
}

PenField make_pen_field(PenRole role, const HidField& h, uint32_t index) {
  PenField f;
  f.role = role;
  f.usage = h.usage_of(index);
  f.report_id = h.report_id;
  f.bit_offset = h.bit_offset + index * h.report_size;
  f.bit_size = h.report_size;
  f.logical_min = h.logical_min;
  f.logical_max = h.logical_max;
  f.physical_min = h.physical_min;
  f.physical_max = h.physical_max;
  f.unit = h.unit;
  f.unit_exponent = h.unit_exponent;
  return f;
}

// Values that can be decoded: at most 32 bits, and a range that is not empty
// unless it is a switch.
bool is_decodable(PenRole role, const HidField& h) {
  return h.report_size >= 1 && h.report_size <= 32 &&
         (is_pen_switch(role) || h.logical_max > h.logical_min);
}

PenLayout& layout_for(PenDecoder& decoder, uint8_t report_id) {
  for (PenLayout& l : decoder.layouts)
    if (l.report_id == report_id) return l;
  PenLayout& added = decoder.layouts.emplace_back();
  added.report_id = report_id;
  return added;
}

}  // namespace

const char* pen_role_name(PenRole role) {
  static constexpr const char* kNames[kPenRoleCount] = {"x",       "y",       "pressure", "tilt_x",
                                                        "tilt_y",  "twist",   "in_range", "tip",
                                                        "barrel1", "barrel2", "eraser",   "invert"};
  return kNames[int(role)];
}

bool is_pen_switch(PenRole role) {
  return role >= PenRole::in_range;
}

PenDecoder build_pen_decoder(const HidDescriptor& descriptor) {
  PenDecoder decoder;
  decoder.uses_report_ids = descriptor.uses_report_ids;
  for (const HidField& h : descriptor.fields) {
    if (h.type != HidReportType::input || h.is_constant() || !h.is_variable()) continue;
    if (!in_pen_collection(descriptor, h.collection)) continue;
    for (uint32_t k = 0; k < h.report_count; ++k) {
      const std::optional<PenRole> role = pen_role(h.usage_of(k));
      if (!role || !is_decodable(*role, h)) continue;
      PenLayout& layout = layout_for(decoder, h.report_id);
      std::optional<PenField>& slot = layout.fields[int(*role)];
      if (!slot) slot = make_pen_field(*role, h, k);  // the first one counts
    }
  }
  std::erase_if(decoder.layouts,
                [](const PenLayout& l) { return !l.has(PenRole::x) || !l.has(PenRole::y); });
  for (PenLayout& layout : decoder.layouts) {
    layout.report_bytes = (descriptor.report_bits(HidReportType::input, layout.report_id) + 7) / 8 +
                          (decoder.uses_report_ids ? 1 : 0);
    for (std::optional<PenField>& f : layout.fields)
      if (f) scale_field(*f);
    scale_position(layout);
  }
  return decoder;
}

uint32_t extract_bits(std::span<const uint8_t> payload, uint32_t bit_offset, uint32_t bit_size) {
  const uint32_t first = bit_offset / 8, last = (bit_offset + bit_size - 1) / 8;
  uint64_t window = 0;  // at most 5 bytes: 32 bits starting anywhere in a byte
  for (uint32_t b = first; b <= last; ++b) window |= uint64_t(payload[b]) << 8 * (b - first);
  window >>= bit_offset % 8;
  return uint32_t(window & ((uint64_t(1) << bit_size) - 1));
}

int64_t extract_value(std::span<const uint8_t> payload, uint32_t bit_offset, uint32_t bit_size,
                      bool is_signed) {
  const uint32_t bits = extract_bits(payload, bit_offset, bit_size);
  const uint64_t sign = uint64_t(1) << (bit_size - 1);
  if (is_signed && (bits & sign)) return int64_t(bits) - int64_t(sign << 1);
  return bits;
}

ReportStatus decode_pen_report(const PenDecoder& decoder, std::span<const uint8_t> report,
                               PenState& out, std::string* reason) {
  auto malformed = [&](const std::string& why) {
    if (reason) *reason = why;
    return ReportStatus::malformed;
  };
  if (report.empty()) return malformed("empty report");
  const uint8_t id = decoder.uses_report_ids ? report[0] : 0;
  const auto layout = std::find_if(decoder.layouts.begin(), decoder.layouts.end(),
                                   [id](const PenLayout& l) { return l.report_id == id; });
  if (layout == decoder.layouts.end()) return ReportStatus::other;
  if (report.size() < layout->report_bytes)
    return malformed("report " + std::to_string(id) + ": " + std::to_string(report.size()) +
                     " bytes, expected " + std::to_string(layout->report_bytes));
  const std::span<const uint8_t> payload = report.subspan(decoder.uses_report_ids ? 1 : 0);
  out = PenState{};
  out.report_id = id;
  for (const std::optional<PenField>& f : layout->fields) {
    if (!f) continue;
    const int64_t raw = extract_value(payload, f->bit_offset, f->bit_size, f->is_signed());
    out.value[int(f->role)] = is_pen_switch(f->role) ? double(raw != 0) : f->physical(raw);
    out.present[int(f->role)] = true;
  }
  return ReportStatus::pen;
}

PenSample to_pen_sample(const PenState& state, double t) {
  auto on = [&](PenRole r) { return state.present[int(r)] && state[r] != 0; };
  PenSample s;
  s.t = t;
  s.x = float(state[PenRole::x]);
  s.y = float(state[PenRole::y]);
  s.pressure = float(std::clamp(state[PenRole::pressure], 0.0, 1.0));
  s.tilt_x = float(std::clamp(state[PenRole::tilt_x], -90.0, 90.0));
  s.tilt_y = float(std::clamp(state[PenRole::tilt_y], -90.0, 90.0));
  s.buttons = (on(PenRole::tip) ? 1u : 0u) | (on(PenRole::barrel1) ? 2u : 0u) |
              (on(PenRole::barrel2) ? 4u : 0u) |
              (on(PenRole::eraser) || on(PenRole::invert) ? 8u : 0u);
  s.in_range = !state.present[int(PenRole::in_range)] || on(PenRole::in_range);
  return s;
}

}  // namespace penmime::tablet
