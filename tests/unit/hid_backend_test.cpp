// The tablet backend without a tablet: sysfs descriptor discovery on a fake
// tree, the lock-free queue, and TabletStream over a fake HID layer (which
// interfaces are picked, samples and timestamps, unplugging, open failures,
// two tablets at once).

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>
#include <thread>

#include "penmime/tablet/hid_layer.h"
#include "penmime/tablet/spsc_queue.h"
#include "penmime/tablet/tablet_stream.h"
#include "test_support.h"

namespace penmime::tablet {
namespace {

using Bytes = std::vector<uint8_t>;

class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("penmime-hid-" + std::to_string(::getpid()) + "-" + std::to_string(counter_++));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  std::filesystem::path path_;
};

TEST(HidrawSysfs, ReadsTheDescriptorOfADeviceNode) {
  TempDir sysfs;
  const Bytes descriptor = {0x05, 0x0D, 0x09, 0x02, 0xA1, 0x01, 0xC0};
  std::filesystem::create_directories(sysfs.path() / "hidraw3" / "device");
  std::ofstream(sysfs.path() / "hidraw3" / "device" / "report_descriptor", std::ios::binary)
      .write(reinterpret_cast<const char*>(descriptor.data()), std::streamsize(descriptor.size()));
  EXPECT_EQ(read_hidraw_report_descriptor("/dev/hidraw3", sysfs.path()), descriptor);
}

TEST(HidrawSysfs, MissingOrForeignNodesSayWhy) {
  TempDir sysfs;
  try {
    read_hidraw_report_descriptor("/dev/hidraw7", sysfs.path());
    FAIL();
  } catch (const TabletError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/dev/hidraw7: no report descriptor at " +
                  (sysfs.path() / "hidraw7/device/report_descriptor").string());
  }
  EXPECT_THROW(read_hidraw_report_descriptor("/dev/input/event3", sysfs.path()), TabletError);
}

TEST(PermissionHint, NamesTheUdevRuleAndHowToLoadIt) {
  const std::string hint = permission_hint("/dev/hidraw3");
  EXPECT_NE(hint.find("/dev/hidraw3"), std::string::npos) << hint;
  EXPECT_NE(hint.find("70-penmime-tablets.rules"), std::string::npos) << hint;
  EXPECT_NE(hint.find("udevadm control --reload-rules"), std::string::npos) << hint;
  EXPECT_EQ(hint.find('\n'), std::string::npos) << "one line";
}

TEST(SpscQueue, KeepsOrderAndDropsWhenFull) {
  SpscQueue<int> q(3);
  EXPECT_EQ(q.capacity(), 4u);
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(q.push(k));
  EXPECT_FALSE(q.push(99));
  EXPECT_EQ(q.dropped(), 1u);
  int v = -1;
  for (int k = 0; k < 4; ++k) {
    ASSERT_TRUE(q.pop(v));
    EXPECT_EQ(v, k);
  }
  EXPECT_FALSE(q.pop(v));
}

TEST(SpscQueue, HandsEverythingAcrossThreadsInOrder) {
  SpscQueue<uint64_t> q(64);
  constexpr uint64_t kCount = 200000;
  std::thread producer([&] {
    for (uint64_t k = 0; k < kCount;)
      if (q.push(k)) ++k;
  });
  uint64_t received = 0, out_of_order = 0, v = 0;
  while (received < kCount) {
    if (!q.pop(v)) continue;
    out_of_order += v != received;
    ++received;
  }
  producer.join();
  EXPECT_EQ(out_of_order, 0u);
}

// A fake device: reports are queued by the test; once `unplug` is set and
// the queue is empty, read fails like hidapi does for a removed device.
struct FakeDevice {
  HidInterface interface;
  Bytes descriptor;
  std::string descriptor_error;  // non-empty: reading the descriptor fails
  std::string open_error;        // non-empty: opening fails

  std::mutex mutex;
  std::condition_variable changed;
  std::deque<Bytes> reports;
  bool unplug = false;
  int open_connections = 0;

  void send(Bytes report) {
    std::lock_guard lock(mutex);
    reports.push_back(std::move(report));
    changed.notify_all();
  }
  void pull_out() {
    std::lock_guard lock(mutex);
    unplug = true;
    changed.notify_all();
  }
};

class FakeConnection : public HidConnection {
 public:
  explicit FakeConnection(FakeDevice& d) : d_(d) {
    std::lock_guard lock(d_.mutex);
    ++d_.open_connections;
  }
  ~FakeConnection() override {
    std::lock_guard lock(d_.mutex);
    --d_.open_connections;
  }
  int read(std::span<uint8_t> buffer, int timeout_ms) override {
    std::unique_lock lock(d_.mutex);
    d_.changed.wait_for(lock, std::chrono::milliseconds(timeout_ms),
                        [&] { return !d_.reports.empty() || d_.unplug; });
    if (d_.reports.empty()) return d_.unplug ? -1 : 0;
    const Bytes r = std::move(d_.reports.front());
    d_.reports.pop_front();
    const size_t n = std::min(r.size(), buffer.size());
    std::copy_n(r.begin(), n, buffer.begin());
    return int(n);
  }
  std::string error() const override { return "hid_read_timeout: device disconnected"; }

 private:
  FakeDevice& d_;
};

class FakeHidLayer : public HidLayer {
 public:
  FakeDevice& add(const std::string& path, const std::string& product, Bytes descriptor) {
    auto d = std::make_unique<FakeDevice>();
    d->interface = {path, 0x056A, 0x0357, 0, "Wacom Co.,Ltd.", product, ""};
    d->descriptor = std::move(descriptor);
    devices_.push_back(std::move(d));
    return *devices_.back();
  }
  FakeDevice& device(const std::string& path) {
    for (auto& d : devices_)
      if (d->interface.path == path) return *d;
    throw std::logic_error("no fake device " + path);
  }

  std::vector<HidInterface> enumerate() override {
    std::vector<HidInterface> out;
    for (auto& d : devices_) out.push_back(d->interface);
    return out;
  }
  std::vector<uint8_t> report_descriptor(const HidInterface& i) override {
    FakeDevice& d = device(i.path);
    if (!d.descriptor_error.empty()) throw TabletError(d.descriptor_error);
    return d.descriptor;
  }
  std::unique_ptr<HidConnection> open(const HidInterface& i) override {
    FakeDevice& d = device(i.path);
    if (!d.open_error.empty()) throw TabletError(d.open_error);
    return std::make_unique<FakeConnection>(d);
  }

 private:
  std::vector<std::unique_ptr<FakeDevice>> devices_;
};

// A boot keyboard: parses, has no pen.
const Bytes kKeyboard = {0x05, 0x01, 0x09, 0x06, 0xA1, 0x01, 0x05, 0x07, 0x19, 0xE0, 0x29, 0xE7,
                         0x15, 0x00, 0x25, 0x01, 0x75, 0x01, 0x95, 0x08, 0x81, 0x02, 0x95, 0x06,
                         0x75, 0x08, 0x25, 0x65, 0x19, 0x00, 0x29, 0x65, 0x81, 0x00, 0xC0};

// Report 16 of the Intuos Pro layout (see hid_descriptor_test.cpp).
Bytes wacom_report(uint32_t x, uint32_t y, uint16_t pressure, bool tip) {
  Bytes r(27, 0);
  r[0] = 0x10;
  r[1] = uint8_t(tip | 1 << 5);  // in range
  for (int k = 0; k < 3; ++k) r[2 + k] = uint8_t(x >> 8 * k), r[5 + k] = uint8_t(y >> 8 * k);
  r[8] = uint8_t(pressure), r[9] = uint8_t(pressure >> 8);
  return r;
}

// Ticks 10 ms per call, from any thread.
struct FakeClock {
  std::shared_ptr<std::atomic<int>> ticks = std::make_shared<std::atomic<int>>(0);
  TabletStream::Clock clock() const {
    return [t = ticks] { return 0.01 * ++*t; };
  }
};

// Pops until `count` samples came or a second passed.
std::vector<PenSample> pop_samples(TabletStream& stream, size_t index, size_t count) {
  std::vector<PenSample> out;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(1);
  PenSample s;
  while (out.size() < count && std::chrono::steady_clock::now() < give_up)
    if (stream.pop(index, s))
      out.push_back(s);
    else
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
  return out;
}

bool wait_until_stopped(const TabletStream& stream, size_t index) {
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (stream.running(index) && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  return !stream.running(index);
}

class TabletBackend : public testing::Test {
 protected:
  void SetUp() override {
    const std::string path = test::shared_data("hid/wacom_pth660_v145.rdesc");
    if (path.empty()) GTEST_SKIP() << "shared test data not found: " PENMIME_SHARED_DATA "/hid";
    wacom_ = test::read_bytes(path);
  }
  Bytes wacom_;
  FakeHidLayer hid_;
};

TEST_F(TabletBackend, SurveyPicksPenInterfacesAndExplainsBrokenOnes) {
  hid_.add("/dev/hidraw0", "Keyboard", kKeyboard);
  hid_.add("/dev/hidraw1", "Intuos Pro M", wacom_);
  hid_.add("/dev/hidraw2", "Unreadable", {}).descriptor_error =
      "/dev/hidraw2: no report descriptor";
  hid_.add("/dev/hidraw3", "Garbled", {0xA1, 0x01});
  int without_pen = -1;
  const std::vector<TabletInfo> found = survey_tablets(hid_, &without_pen);
  EXPECT_EQ(without_pen, 1) << "the keyboard";
  ASSERT_EQ(found.size(), 3u);
  EXPECT_EQ(found[0].device.path, "/dev/hidraw1");
  EXPECT_TRUE(found[0].usable());
  EXPECT_EQ(found[1].problem, "/dev/hidraw2: no report descriptor");
  EXPECT_EQ(found[2].problem,
            "descriptor: byte 2: 1 collection(s) not closed; the innermost opens at byte 0");
  const std::vector<TabletInfo> usable = usable_tablets(found);
  ASSERT_EQ(usable.size(), 1u);
  EXPECT_EQ(usable[0].device.display_name(),
            "Wacom Co.,Ltd. Intuos Pro M (056a:0357, /dev/hidraw1)");
}

TEST_F(TabletBackend, DeliversTimestampedSamplesAndSkipsOtherReports) {
  FakeDevice& tablet = hid_.add("/dev/hidraw1", "Intuos Pro M", wacom_);
  FakeClock clock;
  TabletStream stream(hid_, usable_tablets(survey_tablets(hid_)), clock.clock());
  ASSERT_EQ(stream.tablet_count(), 1u);
  tablet.send(wacom_report(20000, 10000, 0, false));
  tablet.send({0x11, 0, 0, 0, 0, 0, 0, 0, 0});  // ExpressKeys: not a pen report
  tablet.send(Bytes{0x10, 0x20, 0x00});         // a short pen report
  tablet.send(wacom_report(20200, 10000, 8191, true));
  const std::vector<PenSample> s = pop_samples(stream, 0, 2);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_FLOAT_EQ(s[0].x, 100.0f);
  EXPECT_FLOAT_EQ(s[0].y, 50.0f);
  EXPECT_EQ(s[0].buttons, 0u);
  EXPECT_TRUE(s[0].in_range);
  EXPECT_FLOAT_EQ(s[1].x, 101.0f);
  EXPECT_FLOAT_EQ(s[1].pressure, 1.0f);
  EXPECT_EQ(s[1].buttons, 1u);
  EXPECT_LT(s[0].t, s[1].t) << "stamped on arrival";
  EXPECT_DOUBLE_EQ(s[0].t, 0.01);
  EXPECT_EQ(stream.malformed_reports(0), 1u);
  EXPECT_TRUE(stream.running(0));
  EXPECT_EQ(stream.status(0), "");
}

TEST_F(TabletBackend, UnplugStopsTheTabletWithAReasonAndKeepsQueuedSamples) {
  FakeDevice& tablet = hid_.add("/dev/hidraw1", "Intuos Pro M", wacom_);
  TabletStream stream(hid_, usable_tablets(survey_tablets(hid_)));
  tablet.send(wacom_report(20000, 10000, 0, false));
  tablet.pull_out();
  ASSERT_TRUE(wait_until_stopped(stream, 0));
  EXPECT_EQ(stream.status(0),
            "Wacom Co.,Ltd. Intuos Pro M (056a:0357, /dev/hidraw1) stopped (unplugged?): "
            "hid_read_timeout: device disconnected");
  EXPECT_EQ(pop_samples(stream, 0, 1).size(), 1u) << "what came before the unplug is kept";
}

TEST_F(TabletBackend, AFailedOpenLeavesNothingOpenOrRunning) {
  hid_.add("/dev/hidraw1", "Intuos Pro M", wacom_);
  hid_.add("/dev/hidraw2", "Intuos Pro L", wacom_).open_error = permission_hint("/dev/hidraw2");
  try {
    TabletStream stream(hid_, usable_tablets(survey_tablets(hid_)));
    FAIL() << "the second tablet cannot be opened";
  } catch (const TabletError& e) {
    EXPECT_EQ(std::string(e.what()), permission_hint("/dev/hidraw2"));
  }
  EXPECT_EQ(hid_.device("/dev/hidraw1").open_connections, 0);
}

TEST_F(TabletBackend, UnusableInterfacesAreRefused) {
  hid_.add("/dev/hidraw0", "Keyboard", kKeyboard);
  std::vector<TabletInfo> keyboard = {TabletInfo{hid_.enumerate()[0], {}, {}}};
  EXPECT_THROW(TabletStream(hid_, keyboard), TabletError);
}

TEST_F(TabletBackend, TwoTabletsFeedTwoQueues) {
  FakeDevice& left = hid_.add("/dev/hidraw1", "Intuos Pro M", wacom_);
  FakeDevice& right = hid_.add("/dev/hidraw2", "Intuos Pro M", wacom_);
  TabletStream stream(hid_, usable_tablets(survey_tablets(hid_)));
  ASSERT_EQ(stream.tablet_count(), 2u);
  for (int k = 0; k < 50; ++k) {
    left.send(wacom_report(2000 * k, 0, 0, false));
    right.send(wacom_report(0, 2000 * k, 0, false));
  }
  const std::vector<PenSample> a = pop_samples(stream, 0, 50);
  const std::vector<PenSample> b = pop_samples(stream, 1, 50);
  ASSERT_EQ(a.size(), 50u);
  ASSERT_EQ(b.size(), 50u);
  for (int k = 0; k < 50; ++k) {
    EXPECT_FLOAT_EQ(a[k].x, 10.0f * k);
    EXPECT_FLOAT_EQ(a[k].y, 0.0f);
    EXPECT_FLOAT_EQ(b[k].x, 0.0f);
    EXPECT_FLOAT_EQ(b[k].y, 10.0f * k);
  }
}

TEST_F(TabletBackend, StopEndsIdleReadersPromptly) {
  hid_.add("/dev/hidraw1", "Intuos Pro M", wacom_);
  TabletStream stream(hid_, usable_tablets(survey_tablets(hid_)));
  const auto start = std::chrono::steady_clock::now();
  stream.stop();
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
  EXPECT_FALSE(stream.running(0));
  EXPECT_EQ(stream.status(0), "stopped");
  EXPECT_EQ(hid_.device("/dev/hidraw1").open_connections, 1) << "closed with the stream";
}

}  // namespace
}  // namespace penmime::tablet
