#pragma once
// The little penmime needs from a HID library: list interfaces, read their
// report descriptors, open one and read reports. make_hidapi_layer() is the
// real one (hidapi); tests substitute a fake to exercise selection, reading,
// timestamps and unplugging without a tablet.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace penmime::tablet {

// Opening or reading a tablet failed; the message is one line for the user.
struct TabletError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct HidInterface {
  std::string path;  // the HID library's device path, "/dev/hidraw3" on Linux
  uint16_t vendor_id = 0, product_id = 0;
  int interface_number = -1;
  std::string manufacturer, product, serial;

  // "Wacom Co.,Ltd. Intuos Pro M (056a:0357, /dev/hidraw3)"
  std::string display_name() const;
};

class HidConnection {
 public:
  virtual ~HidConnection() = default;
  // Waits up to `timeout_ms` for one report and copies it into `buffer`.
  // Returns its size, 0 when none came, -1 when the device failed or was
  // unplugged (error() then says how).
  virtual int read(std::span<uint8_t> buffer, int timeout_ms) = 0;
  virtual std::string error() const = 0;
};

class HidLayer {
 public:
  virtual ~HidLayer() = default;
  // One entry per device path.
  virtual std::vector<HidInterface> enumerate() = 0;
  // Throws TabletError with the reason when it cannot be read.
  virtual std::vector<uint8_t> report_descriptor(const HidInterface& device) = 0;
  // Throws TabletError; a permission problem names the fix (the udev rule).
  virtual std::unique_ptr<HidConnection> open(const HidInterface& device) = 0;
};

// hidapi; throws TabletError when hidapi cannot start.
std::unique_ptr<HidLayer> make_hidapi_layer();

// Linux: the report descriptor of hidraw node `device_path` ("/dev/hidraw3"),
// read from `sysfs_hidraw`/hidraw3/device/report_descriptor (readable by
// every user, unlike the node itself). Throws TabletError.
std::vector<uint8_t> read_hidraw_report_descriptor(
    const std::string& device_path,
    const std::filesystem::path& sysfs_hidraw = "/sys/class/hidraw");

// What to do when `device_path` may not be opened: on Linux, the udev rule
// shipped as 70-penmime-tablets.rules and the commands that load it.
std::string permission_hint(const std::string& device_path);

}  // namespace penmime::tablet
