// The CameraPort contract (camera_port.hpp), once for every port this build
// has: the same table of good and bad calls, with the same expected status
// and state after each, run over the synthetic camera, the firmware's frame
// buffer camera, a recorded sequence (the file port), the V4L2 port on the
// fake device (tests/port_v4l2), and a scripted port whose hooks return
// whatever a case needs. Port-specific extras follow each port's table.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <didslam/camera_port.hpp>
#include <didslam/sim/synthetic_camera.hpp>

#include "frame_buffer_camera.hpp"

#if DIDSLAM_TEST_HAS_FILE
#include <didslam/file/file_sequence.hpp>

#include "fixtures.hpp"
#endif

#if DIDSLAM_TEST_HAS_V4L2
#include <didslam/v4l2/v4l2_camera.hpp>

#include "fake_v4l2_device.hpp"
#include "v4l2_test_support.hpp"
#endif

namespace didslam {
namespace {

const char* stateName(CameraPort::State s) {
  switch (s) {
    case CameraPort::State::kClosed: return "closed";
    case CameraPort::State::kOpen: return "open";
    case CameraPort::State::kConfigured: return "configured";
    case CameraPort::State::kStarted: return "started";
    case CameraPort::State::kHolding: return "holding";
    case CameraPort::State::kLost: return "lost";
  }
  return "?";
}

// ---------------------------------------------------------------- rigs

/// One port under test and the hands that feed it, as its source would.
class Rig {
 public:
  virtual ~Rig() = default;
  virtual CameraPort& port() = 0;
  /// Makes the next frame ready (a camera captures it); called only right
  /// before an acquire that must succeed.
  virtual void feed() {}
  /// Makes the source vanish (false: this port cannot be lost), and back.
  virtual bool lose() { return false; }
  virtual void restore() {}
};

/// A port whose hooks return `next` once (then kOk again) and count their
/// calls: it shows what CameraPort itself decides.
class ScriptedPort final : public CameraPort {
 public:
  enum Hook { kOpen, kConfigure, kStart, kAcquire, kRelease, kStop, kClose, kHookCount };
  Status next = Status::kOk;
  int calls[kHookCount] = {};

 private:
  Status take(Hook h) {
    ++calls[h];
    const Status s = next;
    next = Status::kOk;
    return s;
  }
  Status doOpen() override { return take(kOpen); }
  Status doConfigure(const CameraRequest&, CameraFormat* granted) override {
    const Status s = take(kConfigure);
    if (s == Status::kOk) *granted = CameraFormat{8, 6, 10.0};
    return s;
  }
  Status doStart() override { return take(kStart); }
  Status doAcquire(int, Frame* frame) override {
    const Status s = take(kAcquire);
    if (s != Status::kOk) return s;
    frame->image = GreyImageView{pixels_, 8, 6, 8};
    frame->timestamp_ns = ++time_ns_;
    frame->sequence = std::uint32_t(time_ns_);
    return s;
  }
  Status doRelease() override { return take(kRelease); }
  Status doStop() override { return take(kStop); }
  void doClose() override {
    ++calls[kClose];
    time_ns_ = 0;
  }

  std::uint8_t pixels_[8 * 6] = {};
  std::int64_t time_ns_ = 0;
};

class ScriptedRig final : public Rig {
 public:
  CameraPort& port() override { return port_; }
  bool lose() override {
    port_.next = Status::kDeviceLost;  // the next hook called reports it
    return true;
  }
  ScriptedPort port_;
};

class SimRig final : public Rig {
 public:
  explicit SimRig(int frames) : camera_(config(frames), buffer_, sizeof buffer_) {}
  CameraPort& port() override { return camera_; }

 private:
  static sim::SyntheticCameraConfig config(int frames) {
    sim::SyntheticCameraConfig c;
    // Small frames: the table renders a dozen of them, under qemu too.
    c.width = 64;
    c.height = 48;
    c.frame_count = frames;
    return c;
  }
  std::uint8_t buffer_[64 * 48];
  sim::SyntheticCamera camera_;
};

class FrameBufferRig final : public Rig {
 public:
  static constexpr int kWidth = 32;
  static constexpr int kHeight = 24;
  CameraPort& port() override { return camera_; }
  void feed() override {
    // What the DMA interrupt does: write where the port lets it, then hand over.
    const MutableGreyImageView target = camera_.dmaTarget();
    REQUIRE(target.valid());
    ++frames_;
    for (int y = 0; y < target.height; ++y)
      for (int x = 0; x < target.width; ++x) target.at(x, y) = std::uint8_t(frames_ + x + y);
    REQUIRE(camera_.transferComplete(kHeight, frames_ * 33333333) == Status::kOk);
  }
  firmware::FrameBufferCamera& camera() { return camera_; }

 private:
  std::uint8_t buffer_[kWidth * kHeight] = {};
  firmware::FrameBufferCamera camera_{buffer_, kWidth, kHeight, 30.0};
  std::int64_t frames_ = 0;
};

#if DIDSLAM_TEST_HAS_FILE
/// A sequence of small PGM frames in a folder the rig creates and removes.
class FileRig final : public Rig {
 public:
  explicit FileRig(int frames) {
    REQUIRE(dir_.ok());
    std::vector<std::string> paths;
    std::vector<std::int64_t> times;
    for (int i = 0; i < frames; ++i) {
      paths.push_back(dir_ / ("frame" + std::to_string(i) + ".pgm"));
      times.push_back(1000000 + std::int64_t(i) * 50000000);
      REQUIRE(test::writeBytes(paths.back(), test::encodePgm(16, 12, 255, test::pattern(16, 12, 1, unsigned(i)))));
    }
    sequence_ = std::make_unique<file::FileSequence>(paths, times);
  }
  CameraPort& port() override { return *sequence_; }

 private:
  test::TempDir dir_;
  std::unique_ptr<file::FileSequence> sequence_;
};
#endif

#if DIDSLAM_TEST_HAS_V4L2
class V4l2Rig final : public Rig {
 public:
  V4l2Rig() : camera_((test::FakeV4l2Device::reset(test::cameraWith(V4L2_PIX_FMT_GREY)), test::fakeOptions())) {}
  CameraPort& port() override { return camera_; }
  void feed() override { test::FakeV4l2Device::pushFrames(1); }
  bool lose() override {
    test::FakeV4l2Device::unplug();
    return true;
  }
  void restore() override { test::FakeV4l2Device::replug(); }
  v4l2::V4l2Camera& camera() { return camera_; }

 private:
  v4l2::V4l2Camera camera_;
};
#endif

// ---------------------------------------------------------------- the table

enum class Call : std::uint8_t {
  kOpen,
  kConfigure,          ///< the default request {0, 0, 0}
  kConfigureNull,      ///< granted == nullptr
  kConfigureNegative,  ///< width -1
  kConfigureNan,       ///< fps NaN
  kStart,
  kAcquire,  ///< timeout 1000 ms; the rig feeds a frame first when kOk is expected
  kAcquireNull,
  kAcquireNegative,  ///< timeout -1
  kRelease,
  kStop,
  kClose,
};

const char* callName(Call c) {
  switch (c) {
    case Call::kOpen: return "open";
    case Call::kConfigure: return "configure";
    case Call::kConfigureNull: return "configure(granted null)";
    case Call::kConfigureNegative: return "configure(width -1)";
    case Call::kConfigureNan: return "configure(fps NaN)";
    case Call::kStart: return "start";
    case Call::kAcquire: return "acquire";
    case Call::kAcquireNull: return "acquire(frame null)";
    case Call::kAcquireNegative: return "acquire(timeout -1)";
    case Call::kRelease: return "release";
    case Call::kStop: return "stop";
    case Call::kClose: return "close";
  }
  return "?";
}

struct Step {
  Call call;
  Status expected;  ///< kOk for close (it returns nothing)
  CameraPort::State after;
};

using S = Status;
using St = CameraPort::State;

// Every state, every call in it, and the ways back: the same for all ports.
// It acquires 6 frames before close/open rewinds, and 1 after.
const Step kTable[] = {
    // Closed: only open (and a harmless close).
    {Call::kAcquire, S::kBadState, St::kClosed},
    {Call::kRelease, S::kBadState, St::kClosed},
    {Call::kStart, S::kBadState, St::kClosed},
    {Call::kStop, S::kBadState, St::kClosed},
    {Call::kConfigure, S::kBadState, St::kClosed},
    {Call::kClose, S::kOk, St::kClosed},
    {Call::kOpen, S::kOk, St::kOpen},
    // Open: configure; bad arguments change nothing.
    {Call::kOpen, S::kBadState, St::kOpen},
    {Call::kStart, S::kBadState, St::kOpen},
    {Call::kAcquire, S::kBadState, St::kOpen},
    {Call::kRelease, S::kBadState, St::kOpen},
    {Call::kStop, S::kBadState, St::kOpen},
    {Call::kConfigureNull, S::kInvalidArgument, St::kOpen},
    {Call::kConfigureNegative, S::kInvalidArgument, St::kOpen},
    {Call::kConfigureNan, S::kInvalidArgument, St::kOpen},
    {Call::kConfigure, S::kOk, St::kConfigured},
    // Configured: configure again, or start.
    {Call::kConfigure, S::kOk, St::kConfigured},
    {Call::kConfigureNull, S::kInvalidArgument, St::kConfigured},
    {Call::kOpen, S::kBadState, St::kConfigured},
    {Call::kAcquire, S::kBadState, St::kConfigured},
    {Call::kRelease, S::kBadState, St::kConfigured},
    {Call::kStop, S::kBadState, St::kConfigured},
    {Call::kStart, S::kOk, St::kStarted},
    // Started: acquire, or stop.
    {Call::kStart, S::kBadState, St::kStarted},
    {Call::kConfigure, S::kBadState, St::kStarted},
    {Call::kOpen, S::kBadState, St::kStarted},
    {Call::kRelease, S::kBadState, St::kStarted},
    {Call::kAcquireNull, S::kInvalidArgument, St::kStarted},
    {Call::kAcquireNegative, S::kInvalidArgument, St::kStarted},
    {Call::kAcquire, S::kOk, St::kHolding},  // frame 1
    // Holding: one frame at a time.
    {Call::kAcquire, S::kBadState, St::kHolding},
    {Call::kAcquireNull, S::kBadState, St::kHolding},
    {Call::kStart, S::kBadState, St::kHolding},
    {Call::kConfigure, S::kBadState, St::kHolding},
    {Call::kOpen, S::kBadState, St::kHolding},
    {Call::kRelease, S::kOk, St::kStarted},
    {Call::kRelease, S::kBadState, St::kStarted},
    {Call::kAcquire, S::kOk, St::kHolding},  // frame 2
    {Call::kRelease, S::kOk, St::kStarted},
    {Call::kAcquire, S::kOk, St::kHolding},  // frame 3
    // stop while holding releases the frame; start again after stop.
    {Call::kStop, S::kOk, St::kConfigured},
    {Call::kRelease, S::kBadState, St::kConfigured},
    {Call::kStop, S::kBadState, St::kConfigured},
    {Call::kStart, S::kOk, St::kStarted},
    {Call::kAcquire, S::kOk, St::kHolding},  // frame 4
    {Call::kRelease, S::kOk, St::kStarted},
    {Call::kStop, S::kOk, St::kConfigured},
    // configure again after stop, then start.
    {Call::kConfigure, S::kOk, St::kConfigured},
    {Call::kStart, S::kOk, St::kStarted},
    {Call::kAcquire, S::kOk, St::kHolding},  // frame 5
    // close from every state; open after close.
    {Call::kClose, S::kOk, St::kClosed},  // from holding
    {Call::kAcquire, S::kBadState, St::kClosed},
    {Call::kRelease, S::kBadState, St::kClosed},
    {Call::kOpen, S::kOk, St::kOpen},
    {Call::kClose, S::kOk, St::kClosed},  // from open
    {Call::kOpen, S::kOk, St::kOpen},
    {Call::kConfigure, S::kOk, St::kConfigured},
    {Call::kClose, S::kOk, St::kClosed},  // from configured
    {Call::kOpen, S::kOk, St::kOpen},
    {Call::kConfigure, S::kOk, St::kConfigured},
    {Call::kStart, S::kOk, St::kStarted},
    {Call::kClose, S::kOk, St::kClosed},  // from started
    {Call::kOpen, S::kOk, St::kOpen},
    {Call::kConfigure, S::kOk, St::kConfigured},
    {Call::kStart, S::kOk, St::kStarted},
    {Call::kAcquire, S::kOk, St::kHolding},  // frame 1 after the rewind
    {Call::kRelease, S::kOk, St::kStarted},
    {Call::kStop, S::kOk, St::kConfigured},
    {Call::kClose, S::kOk, St::kClosed},
    {Call::kClose, S::kOk, St::kClosed},  // twice
};

bool sameFrame(const Frame& a, const Frame& b) {
  return a.image.data == b.image.data && a.image.width == b.image.width && a.image.height == b.image.height &&
         a.image.stride == b.image.stride && a.timestamp_ns == b.timestamp_ns && a.sequence == b.sequence;
}

/// Runs `steps` on the rig's port: after each call its status and state
/// must be the step's. A refused call must not write the frame it was given;
/// a delivered frame has the granted size and a later time than the one
/// before it (since the last open).
void runSteps(Rig& rig, const Step* steps, std::size_t count) {
  CameraPort& port = rig.port();
  CameraFormat granted;
  std::int64_t last_time_ns = std::numeric_limits<std::int64_t>::min();
  for (std::size_t i = 0; i < count; ++i) {
    const Step& step = steps[i];
    INFO("step " << i << ": " << callName(step.call) << " in state " << stateName(port.state()));
    Status s = Status::kOk;
    Frame frame;
    frame.timestamp_ns = -12345;  // a sentinel a refused acquire must leave alone
    const Frame untouched = frame;
    switch (step.call) {
      case Call::kOpen:
        s = port.open();
        if (s == Status::kOk) last_time_ns = std::numeric_limits<std::int64_t>::min();
        break;
      case Call::kConfigure: s = port.configure(CameraRequest{}, &granted); break;
      case Call::kConfigureNull: s = port.configure(CameraRequest{}, nullptr); break;
      case Call::kConfigureNegative: s = port.configure(CameraRequest{-1, 0, 0.0}, &granted); break;
      case Call::kConfigureNan:
        s = port.configure(CameraRequest{0, 0, std::numeric_limits<double>::quiet_NaN()}, &granted);
        break;
      case Call::kStart: s = port.start(); break;
      case Call::kAcquire:
        if (step.expected == Status::kOk) rig.feed();
        s = port.acquire(1000, &frame);
        break;
      case Call::kAcquireNull: s = port.acquire(1000, nullptr); break;
      case Call::kAcquireNegative: s = port.acquire(-1, &frame); break;
      case Call::kRelease: s = port.release(); break;
      case Call::kStop: s = port.stop(); break;
      case Call::kClose: port.close(); break;
    }
    CHECK(s == step.expected);
    CHECK_MESSAGE(port.state() == step.after, "state ", stateName(port.state()), ", expected ",
                  stateName(step.after));
    if (s == Status::kBadState) CHECK(std::string(port.lastRefusal()).size() > 0);
    if (step.call == Call::kAcquire || step.call == Call::kAcquireNegative) {
      if (s == Status::kOk) {
        CHECK(frame.image.valid());
        CHECK(frame.image.width == granted.width);
        CHECK(frame.image.height == granted.height);
        CHECK(frame.timestamp_ns > last_time_ns);
        last_time_ns = frame.timestamp_ns;
      } else {
        CHECK(sameFrame(frame, untouched));
      }
    }
  }
}

void runContract(Rig& rig) { runSteps(rig, kTable, sizeof kTable / sizeof kTable[0]); }

/// A finite source: kEndOfStream after the last frame, sticky until close;
/// stop and start work meanwhile; close and open rewind.
void runEndOfStream(Rig& rig, int frames) {
  CameraPort& port = rig.port();
  CameraFormat granted;
  Frame frame;
  REQUIRE(port.open() == Status::kOk);
  REQUIRE(port.configure(CameraRequest{}, &granted) == Status::kOk);
  REQUIRE(port.start() == Status::kOk);
  for (int i = 0; i < frames; ++i) {
    REQUIRE(port.acquire(0, &frame) == Status::kOk);
    REQUIRE(port.release() == Status::kOk);
  }
  CHECK(port.acquire(0, &frame) == Status::kEndOfStream);
  CHECK(port.state() == CameraPort::State::kStarted);
  CHECK(port.release() == Status::kBadState);
  CHECK(port.acquire(0, &frame) == Status::kEndOfStream);
  CHECK(port.acquire(0, nullptr) == Status::kInvalidArgument);  // arguments are still checked
  CHECK(port.stop() == Status::kOk);
  CHECK(port.start() == Status::kOk);
  CHECK(port.acquire(0, &frame) == Status::kEndOfStream);
  port.close();
  REQUIRE(port.open() == Status::kOk);
  REQUIRE(port.configure(CameraRequest{}, &granted) == Status::kOk);
  REQUIRE(port.start() == Status::kOk);
  CHECK(port.acquire(0, &frame) == Status::kOk);
  CHECK(frame.sequence == 0u);
  port.close();
}

/// A source that vanishes mid-stream: kDeviceLost, sticky for every call but
/// close; open works again once the source is back.
void runLost(Rig& rig) {
  CameraPort& port = rig.port();
  CameraFormat granted;
  Frame frame;
  REQUIRE(port.open() == Status::kOk);
  REQUIRE(port.configure(CameraRequest{}, &granted) == Status::kOk);
  REQUIRE(port.start() == Status::kOk);
  rig.feed();
  REQUIRE(port.acquire(1000, &frame) == Status::kOk);
  REQUIRE(port.release() == Status::kOk);
  REQUIRE(rig.lose());
  CHECK(port.acquire(1000, &frame) == Status::kDeviceLost);
  CHECK(port.state() == CameraPort::State::kLost);
  CHECK(port.acquire(1000, &frame) == Status::kDeviceLost);
  CHECK(port.acquire(1000, nullptr) == Status::kDeviceLost);
  CHECK(port.release() == Status::kDeviceLost);
  CHECK(port.stop() == Status::kDeviceLost);
  CHECK(port.start() == Status::kDeviceLost);
  CHECK(port.configure(CameraRequest{}, &granted) == Status::kDeviceLost);
  CHECK(port.open() == Status::kDeviceLost);
  CHECK(port.state() == CameraPort::State::kLost);
  port.close();
  CHECK(port.state() == CameraPort::State::kClosed);
  rig.restore();
  REQUIRE(port.open() == Status::kOk);
  REQUIRE(port.configure(CameraRequest{}, &granted) == Status::kOk);
  REQUIRE(port.start() == Status::kOk);
  rig.feed();
  CHECK(port.acquire(1000, &frame) == Status::kOk);
  port.close();
}

}  // namespace

// ---------------------------------------------------------------- the ports

TEST_CASE("camera contract: the scripted port") {
  ScriptedRig rig;
  runContract(rig);
  runLost(rig);
}

TEST_CASE("camera contract: the synthetic camera") {
  SimRig rig(16);
  runContract(rig);
  SimRig finite(3);
  runEndOfStream(finite, 3);
}

TEST_CASE("camera contract: the firmware's frame buffer camera") {
  FrameBufferRig rig;
  runContract(rig);
}

#if DIDSLAM_TEST_HAS_FILE
TEST_CASE("camera contract: the file port") {
  FileRig rig(8);
  runContract(rig);
  FileRig finite(3);
  runEndOfStream(finite, 3);
}
#endif

#if DIDSLAM_TEST_HAS_V4L2
TEST_CASE("camera contract: the V4L2 port on the fake device") {
  {
    V4l2Rig rig;
    runContract(rig);
    CHECK_FALSE(test::FakeV4l2Device::stats().open);  // close closed the device
  }
  V4l2Rig rig;
  runLost(rig);
  CHECK_FALSE(test::FakeV4l2Device::stats().open);
}
#endif

// ---------------------------------------------------------------- extras

TEST_CASE("camera contract: what CameraPort decides from a port's failures") {
  ScriptedPort port;
  CameraFormat granted;
  Frame frame;
  using H = ScriptedPort;

  SUBCASE("a failed open leaves the port closed, kDeviceLost included; open may be retried") {
    port.next = Status::kNotFound;
    CHECK(port.open() == Status::kNotFound);
    CHECK(port.state() == CameraPort::State::kClosed);
    port.next = Status::kDeviceLost;  // busy
    CHECK(port.open() == Status::kDeviceLost);
    CHECK(port.state() == CameraPort::State::kClosed);
    CHECK(port.open() == Status::kOk);
    port.close();
    CHECK(port.calls[H::kClose] == 1);  // failed opens are not closed
  }
  SUBCASE("a failed configure leaves the port open and unconfigured, but its kInvalidArgument changes nothing") {
    REQUIRE(port.open() == Status::kOk);
    REQUIRE(port.configure(CameraRequest{}, &granted) == Status::kOk);
    port.next = Status::kInvalidArgument;
    CHECK(port.configure(CameraRequest{}, &granted) == Status::kInvalidArgument);
    CHECK(port.state() == CameraPort::State::kConfigured);
    port.next = Status::kUnsupportedFormat;
    CHECK(port.configure(CameraRequest{}, &granted) == Status::kUnsupportedFormat);
    CHECK(port.state() == CameraPort::State::kOpen);
    CHECK(port.start() == Status::kBadState);
    CHECK(port.calls[H::kStart] == 0);
  }
  SUBCASE("a failed start leaves the port configured") {
    REQUIRE(port.open() == Status::kOk);
    REQUIRE(port.configure(CameraRequest{}, &granted) == Status::kOk);
    port.next = Status::kUnsupportedFormat;
    CHECK(port.start() == Status::kUnsupportedFormat);
    CHECK(port.state() == CameraPort::State::kConfigured);
    CHECK(port.start() == Status::kOk);
  }
  SUBCASE("kTimeout and kBadData leave the port started; kEndOfStream is sticky without asking the port") {
    REQUIRE(port.open() == Status::kOk);
    REQUIRE(port.configure(CameraRequest{}, &granted) == Status::kOk);
    REQUIRE(port.start() == Status::kOk);
    port.next = Status::kTimeout;
    CHECK(port.acquire(0, &frame) == Status::kTimeout);
    CHECK(port.state() == CameraPort::State::kStarted);
    port.next = Status::kBadData;
    CHECK(port.acquire(0, &frame) == Status::kBadData);
    CHECK(port.state() == CameraPort::State::kStarted);
    port.next = Status::kEndOfStream;
    CHECK(port.acquire(0, &frame) == Status::kEndOfStream);
    CHECK(port.acquire(0, &frame) == Status::kEndOfStream);
    CHECK(port.calls[H::kAcquire] == 3);
    CHECK(port.stop() == Status::kOk);
    CHECK(port.start() == Status::kOk);
    CHECK(port.acquire(0, &frame) == Status::kEndOfStream);
    CHECK(port.calls[H::kAcquire] == 3);
    port.close();
    REQUIRE(port.open() == Status::kOk);
    REQUIRE(port.configure(CameraRequest{}, &granted) == Status::kOk);
    REQUIRE(port.start() == Status::kOk);
    CHECK(port.acquire(0, &frame) == Status::kOk);
    CHECK(port.calls[H::kAcquire] == 4);
  }
  SUBCASE("stop while holding releases first; close unwinds release, stop, close once each") {
    REQUIRE(port.open() == Status::kOk);
    REQUIRE(port.configure(CameraRequest{}, &granted) == Status::kOk);
    REQUIRE(port.start() == Status::kOk);
    REQUIRE(port.acquire(0, &frame) == Status::kOk);
    CHECK(port.stop() == Status::kOk);
    CHECK(port.calls[H::kRelease] == 1);
    CHECK(port.calls[H::kStop] == 1);
    REQUIRE(port.start() == Status::kOk);
    REQUIRE(port.acquire(0, &frame) == Status::kOk);
    port.close();
    CHECK(port.calls[H::kRelease] == 2);
    CHECK(port.calls[H::kStop] == 2);
    CHECK(port.calls[H::kClose] == 1);
    port.close();  // closed: nothing more
    CHECK(port.calls[H::kClose] == 1);
  }
  SUBCASE("kDeviceLost from configure, start, release or stop is sticky too; close after it only closes") {
    for (int where = 0; where < 4; ++where) {
      INFO("lost in call " << where);
      ScriptedPort p;
      REQUIRE(p.open() == Status::kOk);
      if (where == 0) p.next = Status::kDeviceLost;
      Status s = p.configure(CameraRequest{}, &granted);
      if (where > 0) {
        REQUIRE(s == Status::kOk);
        if (where == 1) p.next = Status::kDeviceLost;
        s = p.start();
      }
      if (where > 1) {
        REQUIRE(s == Status::kOk);
        REQUIRE(p.acquire(0, &frame) == Status::kOk);
        p.next = Status::kDeviceLost;
        s = where == 2 ? p.release() : p.stop();
      }
      CHECK(s == Status::kDeviceLost);
      CHECK(p.state() == CameraPort::State::kLost);
      CHECK(p.acquire(0, &frame) == Status::kDeviceLost);
      const int releases = p.calls[H::kRelease];
      const int stops = p.calls[H::kStop];
      p.close();
      CHECK(p.calls[H::kRelease] == releases);
      CHECK(p.calls[H::kStop] == stops);
      CHECK(p.calls[H::kClose] == 1);
      CHECK(p.state() == CameraPort::State::kClosed);
      CHECK(p.open() == Status::kOk);
    }
  }
}

TEST_CASE("camera contract: the frame buffer camera never lets the DMA overwrite a held frame") {
  FrameBufferRig rig;
  firmware::FrameBufferCamera& camera = rig.camera();
  CameraFormat granted;
  Frame frame;
  CHECK_FALSE(camera.dmaTarget().valid());  // closed
  REQUIRE(camera.open() == Status::kOk);
  REQUIRE(camera.configure(CameraRequest{}, &granted) == Status::kOk);
  CHECK_FALSE(camera.dmaTarget().valid());  // not started
  REQUIRE(camera.start() == Status::kOk);
  CHECK(camera.acquire(0, &frame) == Status::kTimeout);  // nothing transferred yet
  rig.feed();
  CHECK_FALSE(camera.dmaTarget().valid());  // the finished frame waits for acquire
  REQUIRE(camera.acquire(0, &frame) == Status::kOk);
  CHECK_FALSE(camera.dmaTarget().valid());  // held
  CHECK(camera.transferComplete(FrameBufferRig::kHeight, 1) == Status::kBadState);
  REQUIRE(camera.release() == Status::kOk);
  CHECK(camera.dmaTarget().valid());
  REQUIRE(camera.stop() == Status::kOk);
  CHECK_FALSE(camera.dmaTarget().valid());
  camera.close();
}

#if DIDSLAM_TEST_HAS_V4L2
TEST_CASE("camera contract: a refused call leaves the V4L2 port's lastError alone") {
  V4l2Rig rig;
  v4l2::V4l2Camera& camera = rig.camera();
  Frame frame;
  CHECK(camera.acquire(0, &frame) == Status::kBadState);
  CHECK(camera.lastError().empty());
  CHECK(std::string(camera.lastRefusal()) == "acquire: not started");
}
#endif

}  // namespace didslam
