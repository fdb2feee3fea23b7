// Fuzz target: the HID report-descriptor parser and the pen report decoder
// (DESIGN §7 "Devices"), a trust boundary: both read bytes a USB device sends.
//
// Input: a little-endian u16 descriptor length, the descriptor, then reports,
// each a length byte followed by that many bytes (as hidapi delivers them).
// Truncated lengths are cut to what the input holds.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>

#include "fuzz_checks.h"
#include "penmime/tablet/hid_descriptor.h"
#include "penmime/tablet/pen_decoder.h"

namespace {

using namespace penmime::tablet;

void decode_reports(const PenDecoder& decoder, std::span<const uint8_t> rest) {
  while (!rest.empty()) {
    const size_t length = std::min<size_t>(rest[0], rest.size() - 1);
    const std::span<const uint8_t> report = rest.subspan(1, length);
    rest = rest.subspan(1 + length);
    PenState state;
    std::string reason;
    const ReportStatus status = decode_pen_report(decoder, report, state, &reason);
    if (status == ReportStatus::malformed) penmime::fuzz::check_one_line(reason);
    if (status != ReportStatus::pen) continue;
    const penmime::PenSample s = to_pen_sample(state, 0.0);
    penmime::fuzz::check(s.pressure >= 0 && s.pressure <= 1, "pressure outside 0..1");
    penmime::fuzz::check(std::abs(s.tilt_x) <= 90 && std::abs(s.tilt_y) <= 90,
                         "tilt outside ±90 degrees");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  const std::span<const uint8_t> input(data, size);
  const size_t length = std::min<size_t>(size_t(data[0]) | size_t(data[1]) << 8, size - 2);
  try {
    const HidDescriptor descriptor = parse_hid_descriptor(input.subspan(2, length));
    for (const HidField& f : descriptor.fields) {
      const uint32_t bits = descriptor.report_bits(f.type, f.report_id);
      penmime::fuzz::check(
          uint64_t(f.bit_offset) + uint64_t(f.report_size) * f.report_count <= bits,
          "a field past the end of its report");
    }
    const PenDecoder decoder = build_pen_decoder(descriptor);
    for (const PenLayout& layout : decoder.layouts) {
      const uint64_t payload_bits = 8 * uint64_t(layout.report_bytes - decoder.uses_report_ids);
      for (const auto& f : layout.fields)
        if (f)
          penmime::fuzz::check(uint64_t(f->bit_offset) + f->bit_size <= payload_bits,
                               "a pen field past the end of its report");
    }
    decode_reports(decoder, input.subspan(2 + length));
  } catch (const HidDescriptorError& e) {
    penmime::fuzz::check_one_line(e.what());
  }
  return 0;
}
