#pragma once
// HID report descriptors (USB HID 1.11, §6.2.2): the byte string a device sends
// to say what its reports contain. parse_hid_descriptor walks the items and
// returns every data field with its place in its report, ranges and units.
//
// Conventions (the ones Linux hid-core uses, so offsets match `hid-decode`):
// - Bit offsets count from the first bit after the report-ID byte.
// - A minimum is signed; the matching maximum is read unsigned when the
//   minimum in force at the main item is >= 0 (descriptors write 0..65535 as
//   `27 FF FF 00 00` or as `26 FF FF`, and the second must not turn into -1).
// - A Unit Exponent of 0..15 is a 4-bit two's-complement nibble (0x0D = -3).
// - A Usage of 1 or 2 bytes takes the Usage Page in force when it is read;
//   a 4-byte Usage carries its own page in its high 16 bits.

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace penmime::tablet {

// "descriptor: byte 57: reason" — the offset is that of the offending item.
struct HidDescriptorError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class HidReportType : uint8_t { input, output, feature };

// Usage = page << 16 | id.
constexpr uint32_t hid_usage(uint16_t page, uint16_t id) {
  return uint32_t(page) << 16 | id;
}
constexpr uint16_t hid_usage_page(uint32_t usage) {
  return uint16_t(usage >> 16);
}
constexpr uint16_t hid_usage_id(uint32_t usage) {
  return uint16_t(usage & 0xFFFF);
}

struct HidCollection {
  uint8_t type = 0;  // 0 physical, 1 application, 2 logical, ...
  uint32_t usage = 0;
  int parent = -1;  // index into HidDescriptor::collections, -1 at top level
};

// Flags of an Input/Output/Feature item (HID 1.11 §6.2.2.5).
enum HidFieldFlags : uint32_t {
  kHidConstant = 1 << 0,
  kHidVariable = 1 << 1,
  kHidRelative = 1 << 2,
  kHidWrap = 1 << 3,
};

// One Input, Output or Feature item: report_count values of report_size bits.
struct HidField {
  HidReportType type = HidReportType::input;
  uint8_t report_id = 0;  // 0 when the descriptor uses no report IDs
  uint32_t bit_offset = 0;
  uint32_t report_size = 0;  // bits per value
  uint32_t report_count = 0;
  uint32_t flags = 0;
  // Variable fields: one usage per value (the last repeats when fewer were
  // given). Array fields: the usages the values index, from Usage Minimum up.
  std::vector<uint32_t> usages;
  int64_t logical_min = 0, logical_max = 0;
  int64_t physical_min = 0, physical_max = 0;
  uint32_t unit = 0;
  int32_t unit_exponent = 0;
  int collection = -1;             // innermost enclosing collection
  uint32_t descriptor_offset = 0;  // byte offset of the main item

  bool is_constant() const { return flags & kHidConstant; }
  bool is_variable() const { return flags & kHidVariable; }
  // The usage of value `index` of a variable field (0 if there is none).
  uint32_t usage_of(uint32_t index) const;
};

struct HidReportSize {
  HidReportType type = HidReportType::input;
  uint8_t report_id = 0;
  uint32_t bits = 0;  // payload, without the report-ID byte
  uint32_t bytes_with_id(bool uses_report_ids) const { return (bits + 7) / 8 + uses_report_ids; }
};

struct HidDescriptor {
  std::vector<HidCollection> collections;
  std::vector<HidField> fields;        // in descriptor order
  std::vector<HidReportSize> reports;  // in order of first appearance
  bool uses_report_ids = false;

  // Payload bits of a report, 0 if the descriptor does not declare it.
  uint32_t report_bits(HidReportType type, uint8_t report_id) const;
};

// Limits past which a descriptor is rejected as corrupt (Linux uses the same).
constexpr uint32_t kHidMaxReportSize = 256;     // bits per value
constexpr uint32_t kHidMaxReportCount = 12288;  // values per item, usages per item
constexpr uint32_t kHidMaxReportBytes = 16384;  // per report
constexpr int kHidMaxStackDepth = 32;           // Push and Collection nesting
// Per descriptor: each item may name 12,288 usages, so without a bound a few
// bytes of descriptor would cost 48 KB. Far above any real device's.
constexpr uint32_t kHidMaxDescriptorUsages = 65536;
constexpr uint32_t kHidMaxDescriptorFields = 65536;

// Throws HidDescriptorError on truncated items, unknown or misplaced items,
// unbalanced collections, Pop without Push, absurd sizes or counts, more
// usages or fields than a descriptor may hold.
HidDescriptor parse_hid_descriptor(std::span<const uint8_t> bytes);

const char* hid_report_type_name(HidReportType type);

}  // namespace penmime::tablet
