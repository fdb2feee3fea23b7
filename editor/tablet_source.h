#pragma once
// A live tablet as the preview's pen (DESIGN §7 "Devices"): the first usable
// tablet read through runtime/tablet on its own thread, one device's queue
// drained each frame. Without PENMIME_TABLET in the build, it says so.

#include <memory>
#include <string>
#include <vector>

#include "penmime/pen_sample.h"

namespace penmime::editor {

class TabletSource {
 public:
  // Looks for tablets and starts reading the first usable one; never throws:
  // status() says what was found.
  TabletSource();
  ~TabletSource();
  TabletSource(const TabletSource&) = delete;

  // True while a tablet is being read.
  bool reading() const;
  // "Wacom ... (056a:0357, /dev/hidraw3)", "no tablet: ...", or why it stopped.
  std::string status() const;
  // Appends the samples that arrived since the last call (seconds on the editor's steady clock).
  void drain(std::vector<PenSample>& out);

 private:
  struct Stream;
  std::unique_ptr<Stream> stream_;
  std::string problem_;
};

}  // namespace penmime::editor
