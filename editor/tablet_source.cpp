#include "tablet_source.h"

#include <chrono>

#ifdef PENMIME_HAS_TABLET
#include "penmime/tablet/tablet_stream.h"
#endif

namespace penmime::editor {

#ifdef PENMIME_HAS_TABLET

struct TabletSource::Stream {
  std::unique_ptr<tablet::HidLayer> hid;
  std::unique_ptr<tablet::TabletStream> stream;
};

TabletSource::TabletSource() {
  try {
    auto hid = tablet::make_hidapi_layer();
    const std::vector<tablet::TabletInfo> found = tablet::survey_tablets(*hid);
    const std::vector<tablet::TabletInfo> usable = tablet::usable_tablets(found);
    if (usable.empty()) {
      problem_ = found.empty() ? "no tablet found" : "no usable tablet: " + found.front().problem;
      return;
    }
    // The steady clock in seconds: the figure aligns its clock to the first sample.
    auto stream = std::make_unique<tablet::TabletStream>(
        *hid, std::vector<tablet::TabletInfo>{usable.front()}, [] {
          return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
              .count();
        });
    stream_ = std::make_unique<Stream>(Stream{std::move(hid), std::move(stream)});
  } catch (const std::exception& e) {
    problem_ = std::string("no tablet: ") + e.what();
  }
}

TabletSource::~TabletSource() = default;

bool TabletSource::reading() const {
  return stream_ && stream_->stream->running(0);
}

std::string TabletSource::status() const {
  if (!stream_) return problem_;
  const tablet::TabletStream& s = *stream_->stream;
  return s.running(0) ? s.tablet(0).device.display_name() : s.status(0);
}

void TabletSource::drain(std::vector<PenSample>& out) {
  if (!stream_) return;
  for (PenSample s; stream_->stream->pop(0, s);) out.push_back(s);
}

#else

struct TabletSource::Stream {};

TabletSource::TabletSource()
    : problem_("no tablet: built without tablet support (PENMIME_TABLET)") {}
TabletSource::~TabletSource() = default;
bool TabletSource::reading() const {
  return false;
}
std::string TabletSource::status() const {
  return problem_;
}
void TabletSource::drain(std::vector<PenSample>&) {}

#endif

}  // namespace penmime::editor
