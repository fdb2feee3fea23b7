#pragma once
// Live tablets: find the HID interfaces that carry a pen, read each on its own
// thread, and hand timestamped PenSamples to the animation loop through one
// lock-free queue per tablet (two pens can drive two figures).
//
//   auto hid = make_hidapi_layer();
//   TabletStream stream(*hid, usable_tablets(survey_tablets(*hid)));
//   std::vector<PenSample> fresh;
//   for (;;) {  // each animation frame
//     fresh.clear();
//     for (PenSample s; stream.pop(0, s);) fresh.push_back(s);
//     figure.update(dt, fresh);
//     if (!stream.running(0)) show(stream.status(0));  // unplugged
//   }
//
// Sample times come from the stream's clock (seconds since it was made,
// unless the application passes the clock its animation runs on).

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "penmime/pen_sample.h"
#include "penmime/tablet/hid_layer.h"
#include "penmime/tablet/pen_decoder.h"
#include "penmime/tablet/spsc_queue.h"

namespace penmime::tablet {

struct TabletInfo {
  HidInterface device;
  PenDecoder pen;
  std::string problem;  // why it cannot be used; empty when it can

  bool usable() const { return pen.has_pen() && problem.empty(); }
};

// Every interface that has a pen, or whose descriptor could not be read or
// parsed (it may be a tablet; `problem` says what went wrong). Interfaces
// whose descriptor parses without a pen collection are left out and counted
// in `*without_pen`.
std::vector<TabletInfo> survey_tablets(HidLayer& layer, int* without_pen = nullptr);
std::vector<TabletInfo> usable_tablets(std::vector<TabletInfo> tablets);

class TabletStream {
 public:
  // Seconds on a monotonic clock; the default counts from construction.
  using Clock = std::function<double()>;
  static constexpr size_t kQueueCapacity = 4096;  // 4 s at Wacom's 1 kHz report rate worst case
  static constexpr int kReadTimeoutMs = 50;       // how soon a reader notices stop()

  // Opens every tablet and starts reading; throws TabletError when one cannot
  // be opened (nothing is left running then).
  TabletStream(HidLayer& layer, std::vector<TabletInfo> tablets, Clock clock = {});
  ~TabletStream();
  TabletStream(const TabletStream&) = delete;
  TabletStream& operator=(const TabletStream&) = delete;

  size_t tablet_count() const { return readers_.size(); }
  const TabletInfo& tablet(size_t index) const;

  // Consumer side (one thread): the next pen sample of tablet `index`.
  bool pop(size_t index, PenSample& out);

  // False once the tablet stopped (unplugged or failed); status() says why.
  bool running(size_t index) const;
  std::string status(size_t index) const;
  size_t dropped_samples(size_t index) const;
  size_t malformed_reports(size_t index) const;

  // Stops every reader thread and waits for them; called by the destructor.
  void stop();

 private:
  struct Reader;
  static void read_loop(Reader& reader, const Clock& clock, const std::atomic<bool>& stopping);

  Clock clock_;
  std::atomic<bool> stopping_{false};
  std::vector<std::unique_ptr<Reader>> readers_;
};

}  // namespace penmime::tablet
