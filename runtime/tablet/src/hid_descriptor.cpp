#include "penmime/tablet/hid_descriptor.h"

#include <algorithm>
#include <cstdio>

namespace penmime::tablet {
namespace {

enum ItemType : uint8_t { kMain = 0, kGlobal = 1, kLocal = 2, kReserved = 3 };

enum MainTag : uint8_t {
  kInput = 0x8,
  kOutput = 0x9,
  kCollection = 0xA,
  kFeature = 0xB,
  kEndCollection = 0xC,
};

enum GlobalTag : uint8_t {
  kUsagePage = 0x0,
  kLogicalMinimum = 0x1,
  kLogicalMaximum = 0x2,
  kPhysicalMinimum = 0x3,
  kPhysicalMaximum = 0x4,
  kUnitExponent = 0x5,
  kUnit = 0x6,
  kReportSize = 0x7,
  kReportId = 0x8,
  kReportCount = 0x9,
  kPush = 0xA,
  kPop = 0xB,
};

enum LocalTag : uint8_t { kUsage = 0x0, kUsageMinimum = 0x1, kUsageMaximum = 0x2 };

constexpr uint8_t kLongItemPrefix = 0xFE;

// One short item as it sits in the descriptor.
struct Item {
  uint32_t offset = 0;
  uint8_t type = 0, tag = 0;
  uint32_t size = 0;  // data bytes: 0, 1, 2 or 4
  uint32_t udata = 0;
  int32_t sdata() const {
    if (size == 1) return int8_t(udata);
    if (size == 2) return int16_t(udata);
    return int32_t(udata);
  }
};

// A maximum keeps both readings until the main item knows the minimum's sign.
struct Maximum {
  uint32_t udata = 0;
  int32_t sdata = 0;
  int64_t given(int64_t minimum) const { return minimum >= 0 ? int64_t(udata) : int64_t(sdata); }
};

struct GlobalState {
  uint16_t usage_page = 0;
  int32_t logical_min = 0, physical_min = 0;
  Maximum logical_max, physical_max;
  int32_t unit_exponent = 0;
  uint32_t unit = 0;
  uint32_t report_size = 0, report_count = 0;
  uint8_t report_id = 0;
};

struct LocalState {
  std::vector<uint32_t> usages;
  bool has_minimum = false;
  uint32_t minimum = 0;
};

[[noreturn]] void fail(uint32_t offset, const std::string& reason) {
  throw HidDescriptorError("descriptor: byte " + std::to_string(offset) + ": " + reason);
}

std::string hex(uint32_t value) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%X", value);
  return text;
}

class Parser {
 public:
  explicit Parser(std::span<const uint8_t> bytes) : bytes_(bytes) {}

  HidDescriptor run() {
    uint32_t offset = 0;
    while (offset < bytes_.size()) offset = next_item(offset);
    if (!open_collections_.empty())
      fail(uint32_t(bytes_.size()), std::to_string(open_collections_.size()) +
                                        " collection(s) not closed; the innermost opens at byte " +
                                        std::to_string(collection_offsets_.back()));
    return std::move(out_);
  }

 private:
  // Handles the item at `offset`, returns the offset of the next one.
  uint32_t next_item(uint32_t offset) {
    const size_t left = bytes_.size() - offset - 1;
    if (bytes_[offset] == kLongItemPrefix) {
      // Long items have no tags defined by the standard: skip their data.
      if (left < 2) fail(offset, "truncated long item header");
      const uint32_t size = bytes_[offset + 1];
      if (left - 2 < size)
        fail(offset, "truncated long item: " + std::to_string(size) + " data bytes, " +
                         std::to_string(left - 2) + " left");
      return offset + 3 + size;
    }
    Item item;
    item.offset = offset;
    const uint8_t prefix = bytes_[offset];
    static constexpr uint32_t kSizes[] = {0, 1, 2, 4};
    item.size = kSizes[prefix & 3];
    item.type = (prefix >> 2) & 3;
    item.tag = prefix >> 4;
    if (left < item.size)
      fail(offset, "truncated item " + hex(prefix) + ": " + std::to_string(item.size) +
                       " data bytes, " + std::to_string(left) + " left");
    for (uint32_t k = 0; k < item.size; ++k)
      item.udata |= uint32_t(bytes_[offset + 1 + k]) << 8 * k;
    switch (item.type) {
      case kMain:
        main_item(item);
        break;
      case kGlobal:
        global_item(item);
        break;
      case kLocal:
        local_item(item);
        break;
      default:
        fail(offset, "reserved item type in prefix " + hex(prefix));
    }
    return offset + 1 + item.size;
  }

  void main_item(const Item& item) {
    switch (item.tag) {
      case kInput:
        add_field(item, HidReportType::input);
        break;
      case kOutput:
        add_field(item, HidReportType::output);
        break;
      case kFeature:
        add_field(item, HidReportType::feature);
        break;
      case kCollection:
        open_collection(item);
        break;
      case kEndCollection:
        if (open_collections_.empty()) fail(item.offset, "End Collection without a Collection");
        open_collections_.pop_back();
        collection_offsets_.pop_back();
        break;
      default:
        fail(item.offset, "unknown main item tag " + hex(item.tag));
    }
    local_ = LocalState{};
  }

  void open_collection(const Item& item) {
    if (open_collections_.size() >= size_t(kHidMaxStackDepth))
      fail(item.offset, "collections nested deeper than " + std::to_string(kHidMaxStackDepth));
    HidCollection c;
    c.type = uint8_t(item.udata);
    c.usage = local_.usages.empty() ? 0 : local_.usages.front();
    c.parent = open_collections_.empty() ? -1 : open_collections_.back();
    open_collections_.push_back(int(out_.collections.size()));
    collection_offsets_.push_back(item.offset);
    out_.collections.push_back(c);
  }

  void add_field(const Item& item, HidReportType type) {
    const GlobalState& g = global_;
    HidField f;
    f.type = type;
    f.report_id = g.report_id;
    f.report_size = g.report_size;
    f.report_count = g.report_count;
    f.flags = item.udata;
    f.usages = local_.usages;
    f.logical_min = g.logical_min;
    f.logical_max = g.logical_max.given(g.logical_min);
    f.physical_min = g.physical_min;
    f.physical_max = g.physical_max.given(g.physical_min);
    f.unit = g.unit;
    f.unit_exponent = g.unit_exponent;
    f.collection = open_collections_.empty() ? -1 : open_collections_.back();
    f.descriptor_offset = item.offset;
    if (f.logical_max < f.logical_min)
      fail(item.offset, "Logical Maximum " + std::to_string(f.logical_max) +
                            " is below Logical Minimum " + std::to_string(f.logical_min));
    HidReportSize& report = report_size(type, g.report_id);
    f.bit_offset = report.bits;
    const uint64_t end = uint64_t(report.bits) + uint64_t(f.report_size) * f.report_count;
    if (end > uint64_t(kHidMaxReportBytes) * 8)
      fail(item.offset, std::string(hid_report_type_name(type)) + " report " +
                            std::to_string(g.report_id) + " grows past " +
                            std::to_string(kHidMaxReportBytes) + " bytes");
    report.bits = uint32_t(end);
    if (f.report_size * f.report_count == 0) return;
    if (out_.fields.size() >= kHidMaxDescriptorFields)
      fail(item.offset,
           "more than " + std::to_string(kHidMaxDescriptorFields) + " fields in the descriptor");
    out_.fields.push_back(std::move(f));
  }

  HidReportSize& report_size(HidReportType type, uint8_t id) {
    for (HidReportSize& r : out_.reports)
      if (r.type == type && r.report_id == id) return r;
    out_.reports.push_back({type, id, 0});
    return out_.reports.back();
  }

  void global_item(const Item& item) {
    GlobalState& g = global_;
    switch (item.tag) {
      case kUsagePage:
        if (item.udata > 0xFFFF)
          fail(item.offset, "Usage Page " + hex(item.udata) + " is wider than 16 bits");
        g.usage_page = uint16_t(item.udata);
        break;
      case kLogicalMinimum:
        g.logical_min = item.sdata();
        break;
      case kLogicalMaximum:
        g.logical_max = {item.udata, item.sdata()};
        break;
      case kPhysicalMinimum:
        g.physical_min = item.sdata();
        break;
      case kPhysicalMaximum:
        g.physical_max = {item.udata, item.sdata()};
        break;
      case kUnitExponent:
        g.unit_exponent = item.udata < 16 ? (int32_t(item.udata) ^ 8) - 8 : item.sdata();
        break;
      case kUnit:
        g.unit = item.udata;
        break;
      case kReportSize:
        if (item.udata > kHidMaxReportSize)
          fail(item.offset, "Report Size " + std::to_string(item.udata) +
                                " bits is absurd (limit " + std::to_string(kHidMaxReportSize) +
                                ")");
        g.report_size = item.udata;
        break;
      case kReportCount:
        if (item.udata > kHidMaxReportCount)
          fail(item.offset, "Report Count " + std::to_string(item.udata) + " is absurd (limit " +
                                std::to_string(kHidMaxReportCount) + ")");
        g.report_count = item.udata;
        break;
      case kReportId:
        if (item.udata == 0 || item.udata > 255)
          fail(item.offset, "Report ID " + std::to_string(item.udata) + " is outside 1..255");
        g.report_id = uint8_t(item.udata);
        out_.uses_report_ids = true;
        break;
      case kPush:
        if (pushed_.size() >= size_t(kHidMaxStackDepth))
          fail(item.offset, "Push nested deeper than " + std::to_string(kHidMaxStackDepth));
        pushed_.push_back(g);
        break;
      case kPop:
        if (pushed_.empty()) fail(item.offset, "Pop without a Push");
        g = pushed_.back();
        pushed_.pop_back();
        break;
      default:
        fail(item.offset, "unknown global item tag " + hex(item.tag));
    }
  }

  // A 4-byte usage names its page; a shorter one takes the current page.
  uint32_t full_usage(const Item& item) const {
    return item.size == 4 ? item.udata : hid_usage(global_.usage_page, uint16_t(item.udata));
  }

  void local_item(const Item& item) {
    LocalState& l = local_;
    switch (item.tag) {
      case kUsage:
        add_usages(item, full_usage(item), full_usage(item));
        break;
      case kUsageMinimum:
        l.has_minimum = true;
        l.minimum = full_usage(item);
        break;
      case kUsageMaximum:
        if (!l.has_minimum) fail(item.offset, "Usage Maximum without a Usage Minimum");
        add_usages(item, l.minimum, full_usage(item));
        l.has_minimum = false;
        break;
      default:
        break;  // designators, strings, delimiters: nothing penmime needs
    }
  }

  void add_usages(const Item& item, uint32_t first, uint32_t last) {
    if (hid_usage_page(first) != hid_usage_page(last))
      fail(item.offset, "Usage Minimum and Maximum on different pages");
    if (last < first) fail(item.offset, "Usage Maximum is below Usage Minimum");
    if (local_.usages.size() + (last - first) + 1 > kHidMaxReportCount)
      fail(item.offset, "more than " + std::to_string(kHidMaxReportCount) + " usages in one item");
    usage_count_ += uint64_t(last - first) + 1;
    if (usage_count_ > kHidMaxDescriptorUsages)
      fail(item.offset,
           "more than " + std::to_string(kHidMaxDescriptorUsages) + " usages in the descriptor");
    for (uint64_t u = first; u <= last; ++u) local_.usages.push_back(uint32_t(u));
  }

  std::span<const uint8_t> bytes_;
  HidDescriptor out_;
  GlobalState global_;
  LocalState local_;
  std::vector<GlobalState> pushed_;
  std::vector<int> open_collections_;
  std::vector<uint32_t> collection_offsets_;
  uint64_t usage_count_ = 0;  // usages named by every item so far
};

}  // namespace

uint32_t HidField::usage_of(uint32_t index) const {
  if (usages.empty()) return 0;
  return usages[std::min<size_t>(index, usages.size() - 1)];
}

uint32_t HidDescriptor::report_bits(HidReportType type, uint8_t report_id) const {
  for (const HidReportSize& r : reports)
    if (r.type == type && r.report_id == report_id) return r.bits;
  return 0;
}

HidDescriptor parse_hid_descriptor(std::span<const uint8_t> bytes) {
  if (bytes.empty()) throw HidDescriptorError("descriptor: empty");
  return Parser(bytes).run();
}

const char* hid_report_type_name(HidReportType type) {
  switch (type) {
    case HidReportType::input:
      return "input";
    case HidReportType::output:
      return "output";
    case HidReportType::feature:
      return "feature";
  }
  return "?";
}

}  // namespace penmime::tablet
