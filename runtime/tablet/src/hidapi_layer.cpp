// The HID layer on hidapi. hidapi 0.13 (Debian's) cannot return report
// descriptors, so on Linux they come from sysfs; hidapi 0.14 has
// hid_get_report_descriptor, used elsewhere.

#include <hidapi.h>

#include <cerrno>
#include <set>

#include "penmime/tablet/hid_layer.h"

#ifdef __linux__
#include <unistd.h>
#endif

namespace penmime::tablet {
namespace {

std::string utf8(const wchar_t* text) {
  std::string out;
  for (; text && *text; ++text) {
    const uint32_t c = uint32_t(*text);
    if (c < 0x80) {
      out += char(c);
    } else if (c < 0x800) {
      out += char(0xC0 | c >> 6);
      out += char(0x80 | (c & 0x3F));
    } else if (c < 0x10000) {
      out += char(0xE0 | c >> 12);
      out += char(0x80 | (c >> 6 & 0x3F));
      out += char(0x80 | (c & 0x3F));
    } else {
      out += char(0xF0 | c >> 18);
      out += char(0x80 | (c >> 12 & 0x3F));
      out += char(0x80 | (c >> 6 & 0x3F));
      out += char(0x80 | (c & 0x3F));
    }
  }
  return out;
}

class HidapiConnection final : public HidConnection {
 public:
  explicit HidapiConnection(hid_device* device) : device_(device) {}
  ~HidapiConnection() override { hid_close(device_); }

  int read(std::span<uint8_t> buffer, int timeout_ms) override {
    return hid_read_timeout(device_, buffer.data(), buffer.size(), timeout_ms);
  }
  std::string error() const override { return utf8(hid_error(device_)); }

 private:
  hid_device* device_;
};

// Whether opening failed for lack of permission rather than anything else.
bool is_permission_problem(const std::string& path) {
#ifdef __linux__
  return ::access(path.c_str(), R_OK | W_OK) != 0 && errno == EACCES;
#else
  (void)path;
  return false;
#endif
}

class HidapiLayer final : public HidLayer {
 public:
  HidapiLayer() {
    if (hid_init() != 0) throw TabletError("hidapi: cannot start: " + utf8(hid_error(nullptr)));
  }
  ~HidapiLayer() override { hid_exit(); }

  std::vector<HidInterface> enumerate() override {
    std::vector<HidInterface> out;
    std::set<std::string> seen;  // hidapi lists a device once per top-level collection
    hid_device_info* all = hid_enumerate(0, 0);
    for (const hid_device_info* d = all; d; d = d->next) {
      if (!seen.insert(d->path).second) continue;
      out.push_back({d->path, d->vendor_id, d->product_id, d->interface_number,
                     utf8(d->manufacturer_string), utf8(d->product_string),
                     utf8(d->serial_number)});
    }
    hid_free_enumeration(all);
    return out;
  }

  std::vector<uint8_t> report_descriptor(const HidInterface& device) override {
#if defined(__linux__)
    return read_hidraw_report_descriptor(device.path);
#elif HID_API_VERSION >= HID_API_MAKE_VERSION(0, 14, 0)
    hid_device* handle = open_device(device);
    std::vector<uint8_t> bytes(HID_API_MAX_REPORT_DESCRIPTOR_SIZE);
    const int n = hid_get_report_descriptor(handle, bytes.data(), bytes.size());
    hid_close(handle);
    if (n <= 0) throw TabletError(device.path + ": cannot read the report descriptor");
    bytes.resize(size_t(n));
    return bytes;
#else
    throw TabletError(device.path + ": reading report descriptors needs hidapi 0.14 here");
#endif
  }

  std::unique_ptr<HidConnection> open(const HidInterface& device) override {
    return std::make_unique<HidapiConnection>(open_device(device));
  }

 private:
  static hid_device* open_device(const HidInterface& device) {
    hid_device* handle = hid_open_path(device.path.c_str());
    if (handle) return handle;
    if (is_permission_problem(device.path)) throw TabletError(permission_hint(device.path));
    throw TabletError("cannot open " + device.display_name() + ": " + utf8(hid_error(nullptr)));
  }
};

}  // namespace

std::unique_ptr<HidLayer> make_hidapi_layer() {
  return std::make_unique<HidapiLayer>();
}

}  // namespace penmime::tablet
