#include "penmime/tablet/tablet_stream.h"

#include <algorithm>
#include <chrono>

namespace penmime::tablet {
namespace {

// Large enough for any HID report (Linux's HID_MAX_BUFFER_SIZE), so a long
// report of another kind is never mistaken for a short pen report.
constexpr size_t kReadBufferBytes = kHidMaxReportBytes;

TabletInfo inspect(HidLayer& layer, const HidInterface& device) {
  TabletInfo info{device, {}, {}};
  try {
    const std::vector<uint8_t> bytes = layer.report_descriptor(device);
    info.pen = build_pen_decoder(parse_hid_descriptor(bytes));
  } catch (const std::exception& e) {
    info.problem = e.what();
  }
  return info;
}

TabletStream::Clock seconds_since_now() {
  const auto start = std::chrono::steady_clock::now();
  return [start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
}

}  // namespace

std::vector<TabletInfo> survey_tablets(HidLayer& layer, int* without_pen) {
  std::vector<TabletInfo> tablets;
  int skipped = 0;
  for (const HidInterface& device : layer.enumerate()) {
    TabletInfo info = inspect(layer, device);
    if (info.pen.has_pen() || !info.problem.empty())
      tablets.push_back(std::move(info));
    else
      ++skipped;
  }
  if (without_pen) *without_pen = skipped;
  return tablets;
}

std::vector<TabletInfo> usable_tablets(std::vector<TabletInfo> tablets) {
  std::erase_if(tablets, [](const TabletInfo& t) { return !t.usable(); });
  return tablets;
}

struct TabletStream::Reader {
  TabletInfo info;
  std::unique_ptr<HidConnection> connection;
  SpscQueue<PenSample> queue{kQueueCapacity};
  std::atomic<size_t> malformed{0};
  // The reader thread writes `status` once, then sets `stopped` (release);
  // readers of `status` check `stopped` first (acquire).
  std::string status;
  std::atomic<bool> stopped{false};
  std::thread thread;
};

TabletStream::TabletStream(HidLayer& layer, std::vector<TabletInfo> tablets, Clock clock)
    : clock_(clock ? std::move(clock) : seconds_since_now()) {
  for (TabletInfo& info : tablets) {
    if (!info.usable())
      throw TabletError(info.device.display_name() + ": not a usable tablet" +
                        (info.problem.empty() ? "" : ": " + info.problem));
    auto reader = std::make_unique<Reader>();
    reader->connection = layer.open(info.device);
    reader->info = std::move(info);
    readers_.push_back(std::move(reader));
  }
  // Threads start only once every tablet is open, so a failed open leaves
  // nothing running.
  for (auto& r : readers_)
    r->thread = std::thread(read_loop, std::ref(*r), std::cref(clock_), std::cref(stopping_));
}

TabletStream::~TabletStream() {
  stop();
}

void TabletStream::stop() {
  stopping_.store(true);
  for (auto& r : readers_)
    if (r->thread.joinable()) r->thread.join();
}

void TabletStream::read_loop(Reader& r, const Clock& clock, const std::atomic<bool>& stopping) {
  std::vector<uint8_t> buffer(kReadBufferBytes);
  PenState state;
  while (!stopping.load(std::memory_order_relaxed)) {
    const int n = r.connection->read(buffer, kReadTimeoutMs);
    if (n < 0) {
      r.status = r.info.device.display_name() + " stopped (unplugged?): " + r.connection->error();
      r.stopped.store(true, std::memory_order_release);
      return;
    }
    if (n == 0) continue;
    // Timestamp on arrival: the closest penmime gets to when the pen was there.
    const double t = clock();
    const auto report = std::span<const uint8_t>(buffer).first(std::min(size_t(n), buffer.size()));
    switch (decode_pen_report(r.info.pen, report, state)) {
      case ReportStatus::pen:
        r.queue.push(to_pen_sample(state, t));
        break;
      case ReportStatus::malformed:
        r.malformed.fetch_add(1, std::memory_order_relaxed);
        break;
      case ReportStatus::other:
        break;
    }
  }
  r.status = "stopped";
  r.stopped.store(true, std::memory_order_release);
}

const TabletInfo& TabletStream::tablet(size_t index) const {
  return readers_.at(index)->info;
}

bool TabletStream::pop(size_t index, PenSample& out) {
  return readers_.at(index)->queue.pop(out);
}

bool TabletStream::running(size_t index) const {
  return !readers_.at(index)->stopped.load(std::memory_order_acquire);
}

std::string TabletStream::status(size_t index) const {
  const Reader& r = *readers_.at(index);
  return r.stopped.load(std::memory_order_acquire) ? r.status : std::string();
}

size_t TabletStream::dropped_samples(size_t index) const {
  return readers_.at(index)->queue.dropped();
}

size_t TabletStream::malformed_reports(size_t index) const {
  return readers_.at(index)->malformed.load(std::memory_order_relaxed);
}

}  // namespace penmime::tablet
