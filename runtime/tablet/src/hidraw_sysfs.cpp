// Linux hidraw details: where sysfs keeps a node's report descriptor, and the
// udev rule that lets a logged-in user open tablets.

#include <cstdio>
#include <fstream>
#include <iterator>

#include "penmime/tablet/hid_layer.h"

namespace penmime::tablet {

std::string HidInterface::display_name() const {
  std::string name = manufacturer;
  if (!product.empty()) name += (name.empty() ? "" : " ") + product;
  if (name.empty()) name = "HID device";
  char ids[16];
  std::snprintf(ids, sizeof ids, "%04x:%04x", vendor_id, product_id);
  return name + " (" + ids + ", " + path + ")";
}

std::vector<uint8_t> read_hidraw_report_descriptor(const std::string& device_path,
                                                   const std::filesystem::path& sysfs_hidraw) {
  const std::string node = std::filesystem::path(device_path).filename().string();
  if (node.rfind("hidraw", 0) != 0) throw TabletError(device_path + ": not a hidraw device node");
  const std::filesystem::path file = sysfs_hidraw / node / "device" / "report_descriptor";
  std::ifstream in(file, std::ios::binary);
  if (!in) throw TabletError(device_path + ": no report descriptor at " + file.string());
  std::vector<uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (bytes.empty())
    throw TabletError(device_path + ": empty report descriptor at " + file.string());
  return bytes;
}

std::string permission_hint(const std::string& device_path) {
#ifdef __linux__
  return "no permission to open " + device_path +
         "; install penmime's udev rule (" PENMIME_UDEV_RULE_PATH
         ", put there by `cmake --install`; copy it to /etc/udev/rules.d/ if udev does not read "
         "that folder), then run `sudo udevadm control --reload-rules && sudo udevadm trigger` "
         "and replug the tablet";
#else
  return "no permission to open " + device_path;
#endif
}

}  // namespace penmime::tablet
