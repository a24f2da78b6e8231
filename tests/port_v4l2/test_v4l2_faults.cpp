// V4l2Camera under injected faults: a timeout, EAGAIN storms, EINTR (from
// the driver and from a real signal during poll), EIO mid-stream, unplug
// then replug and reopen, short bytesused and flagged frames.
#include <doctest/doctest.h>

#include <libv4l2.h>
#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <chrono>
#include <string>
#include <thread>

#include "v4l2_test_support.hpp"

using namespace didslam;
using namespace didslam::test;
using didslam::v4l2::V4l2Camera;

namespace {

bool contains(const std::string& s, const char* part) { return s.find(part) != std::string::npos; }

std::atomic<int> g_signals{0};
void countSignal(int) { g_signals.fetch_add(1); }

// SIGUSR1 with a handler and without SA_RESTART: a poll() it interrupts
// returns EINTR (poll is never restarted anyway).
struct SignalHandler {
  struct sigaction old{};
  SignalHandler() {
    struct sigaction sa{};
    sa.sa_handler = countSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    sigaction(SIGUSR1, &sa, &old);
  }
  ~SignalHandler() { sigaction(SIGUSR1, &old, nullptr); }
};

// libv4l2 prints a line for every failed DQBUF; a storm of a million would
// flood the test log. Its log file is a documented global of libv4l2.h.
struct QuietLibv4l2 {
  FILE* saved = v4l2_log_file;
  FILE* null_file = std::fopen("/dev/null", "w");
  QuietLibv4l2() { v4l2_log_file = null_file; }
  ~QuietLibv4l2() {
    v4l2_log_file = saved;
    if (null_file != nullptr) std::fclose(null_file);
  }
};

void sleepMs(int ms) { std::this_thread::sleep_for(std::chrono::milliseconds(ms)); }

Status acquireAndCheck(V4l2Camera& camera, std::uint32_t sequence, long* mismatches) {
  Frame f;
  const Status s = camera.acquire(2000, &f);
  if (s != Status::kOk) return s;
  *mismatches = f.sequence == sequence ? pixelMismatches(f, sequence) : -1;
  return camera.release();
}

}  // namespace

TEST_CASE("nothing arrives: kTimeout after the time asked, and the stream goes on") {
  FakeV4l2Device::reset(cameraWith(V4L2_PIX_FMT_GREY));
  StreamingCamera c({320, 240, 0.0});
  REQUIRE(c.ok());
  Frame f;
  const double t0 = secondsNow();
  CHECK(c.camera.acquire(80, &f) == Status::kTimeout);
  const double waited = secondsNow() - t0;
  CHECK(waited >= 0.079);
  CHECK(waited < 2.0);
  CHECK(c.camera.acquire(0, &f) == Status::kTimeout);  // 0: look, do not wait
  FakeV4l2Device::pushFrames(1);
  long bad = 0;
  CHECK(acquireAndCheck(c.camera, 0, &bad) == Status::kOk);
  CHECK(bad == 0);
}

TEST_CASE("an EAGAIN storm while a frame is ready is ridden out, within the deadline") {
  FakeV4l2Device::reset(cameraWith(V4L2_PIX_FMT_GREY));
  StreamingCamera c({320, 240, 0.0});
  REQUIRE(c.ok());
  QuietLibv4l2 quiet;
  FakeV4l2Device::pushFrames(2);
  FakeV4l2Device::injectDqbufErrno(EAGAIN, 300);
  long bad = -2;
  CHECK(acquireAndCheck(c.camera, 0, &bad) == Status::kOk);
  CHECK(bad == 0);
  CHECK(FakeV4l2Device::stats().dqbuf_calls >= 301);

  // A storm that outlasts the wait: kTimeout, on time, not a hang.
  FakeV4l2Device::injectDqbufErrno(EAGAIN, 1000000000);
  Frame f;
  const double t0 = secondsNow();
  CHECK(c.camera.acquire(60, &f) == Status::kTimeout);
  CHECK(secondsNow() - t0 < 2.0);
}

TEST_CASE("EINTR from the driver is retried") {
  FakeV4l2Device::reset(cameraWith(V4L2_PIX_FMT_YUYV));
  StreamingCamera c({320, 240, 0.0});
  REQUIRE(c.ok());
  FakeV4l2Device::injectDqbufErrno(EINTR, 5);
  FakeV4l2Device::pushFrames(1);
  long bad = -2;
  CHECK(acquireAndCheck(c.camera, 0, &bad) == Status::kOk);
  CHECK(bad == 0);
}

TEST_CASE("a real signal during the wait does not end it early") {
  FakeV4l2Device::reset(cameraWith(V4L2_PIX_FMT_GREY));
  StreamingCamera c({320, 240, 0.0});
  REQUIRE(c.ok());
  SignalHandler handler;
  const pthread_t waiter = pthread_self();
  g_signals = 0;

  SUBCASE("the frame comes after the signal") {
    std::thread camera_side([waiter] {
      sleepMs(40);
      pthread_kill(waiter, SIGUSR1);
      sleepMs(40);
      FakeV4l2Device::pushFrames(1);
    });
    long bad = -2;
    const Status s = acquireAndCheck(c.camera, 0, &bad);
    camera_side.join();
    CHECK(s == Status::kOk);
    CHECK(bad == 0);
    CHECK(g_signals.load() == 1);
  }
  SUBCASE("no frame at all: the full timeout still elapses") {
    std::thread camera_side([waiter] {
      sleepMs(30);
      pthread_kill(waiter, SIGUSR1);
    });
    Frame f;
    const double t0 = secondsNow();
    const Status s = c.camera.acquire(150, &f);
    const double waited = secondsNow() - t0;
    camera_side.join();
    CHECK(s == Status::kTimeout);
    CHECK(waited >= 0.149);
    CHECK(g_signals.load() == 1);
  }
}

TEST_CASE("EIO mid-stream: kDeviceLost, sticky until close; reopening works") {
  FakeV4l2Device::reset(cameraWith(V4L2_PIX_FMT_GREY));
  StreamingCamera c({320, 240, 0.0});
  REQUIRE(c.ok());
  FakeV4l2Device::pushFrames(4);
  long bad = -2;
  REQUIRE(acquireAndCheck(c.camera, 0, &bad) == Status::kOk);
  REQUIRE(acquireAndCheck(c.camera, 1, &bad) == Status::kOk);
  FakeV4l2Device::injectDqbufErrno(EIO, 1);
  Frame f;
  CHECK(c.camera.acquire(1000, &f) == Status::kDeviceLost);
  CHECK(c.camera.lastError() == "/dev/didslam-fake-video0: VIDIOC_DQBUF: Input/output error (EIO)");
  CHECK(c.camera.acquire(1000, &f) == Status::kDeviceLost);
  CHECK(c.camera.release() == Status::kDeviceLost);
  CHECK(c.camera.stop() == Status::kDeviceLost);
  CameraFormat g;
  CHECK(c.camera.configure({320, 240, 0.0}, &g) == Status::kDeviceLost);
  c.camera.close();
  CHECK_FALSE(FakeV4l2Device::stats().open);
  REQUIRE(c.camera.open() == Status::kOk);
  REQUIRE(c.camera.configure({320, 240, 0.0}, &g) == Status::kOk);
  REQUIRE(c.camera.start() == Status::kOk);
  FakeV4l2Device::pushFrames(1);
  bad = -2;
  CHECK(acquireAndCheck(c.camera, 0, &bad) == Status::kOk);
  CHECK(bad == 0);
}

TEST_CASE("unplugged while waiting: kDeviceLost at once; replugged: open, configure, start, frames") {
  FakeV4l2Device::reset(cameraWith(V4L2_PIX_FMT_YUYV));
  StreamingCamera c({640, 480, 30.0});
  REQUIRE(c.ok());
  FakeV4l2Device::pushFrames(1);
  long bad = -2;
  REQUIRE(acquireAndCheck(c.camera, 0, &bad) == Status::kOk);

  std::thread cable([] {
    sleepMs(40);
    FakeV4l2Device::unplug();
  });
  Frame f;
  const double t0 = secondsNow();
  const Status s = c.camera.acquire(5000, &f);
  const double waited = secondsNow() - t0;
  cable.join();
  CHECK(s == Status::kDeviceLost);
  CHECK(waited < 2.5);  // woken by the unplug, not by the 5 s timeout
  CHECK(c.camera.lastError() ==
        "/dev/didslam-fake-video0: VIDIOC_DQBUF: No such device (ENODEV): the camera was unplugged");
  c.camera.close();

  // Still unplugged: the node is gone.
  CHECK(c.camera.open() == Status::kNotFound);
  CHECK(contains(c.camera.lastError(), "(ENOENT)"));

  FakeV4l2Device::replug();
  REQUIRE(c.camera.open() == Status::kOk);
  CameraFormat g;
  REQUIRE(c.camera.configure({640, 480, 30.0}, &g) == Status::kOk);
  REQUIRE(c.camera.start() == Status::kOk);
  FakeV4l2Device::pushFrames(3);
  for (std::uint32_t i = 0; i < 3; ++i) {
    bad = -2;
    CHECK(acquireAndCheck(c.camera, i, &bad) == Status::kOk);
    CHECK(bad == 0);
  }
}

TEST_CASE("unplugged between frames: the next call says so, close always works") {
  FakeV4l2Device::reset(cameraWith(V4L2_PIX_FMT_UYVY));  // through libv4lconvert
  StreamingCamera c({320, 240, 0.0});
  REQUIRE(c.ok());
  FakeV4l2Device::pushFrames(1);
  Frame f;
  REQUIRE(c.camera.acquire(1000, &f) == Status::kOk);
  FakeV4l2Device::unplug();
  CHECK(c.camera.release() == Status::kDeviceLost);
  CHECK(contains(c.camera.lastError(), "ENODEV"));
  c.camera.close();
  FakeV4l2Device::replug();
  REQUIRE(c.camera.open() == Status::kOk);
  CameraFormat g;
  REQUIRE(c.camera.configure({320, 240, 0.0}, &g) == Status::kOk);
  REQUIRE(c.camera.start() == Status::kOk);
  FakeV4l2Device::pushFrames(1);
  long bad = -2;
  CHECK(acquireAndCheck(c.camera, 0, &bad) == Status::kOk);
  CHECK(bad == 0);
}

TEST_CASE("a short bytesused is kBadData: skipped, counted, and the next frame is exact") {
  for (const std::uint32_t fourcc : {std::uint32_t(V4L2_PIX_FMT_GREY), std::uint32_t(V4L2_PIX_FMT_YUYV)}) {
    CAPTURE(fourcc);
    FakeV4l2Device::reset(cameraWith(fourcc));
    StreamingCamera c({320, 240, 0.0});
    REQUIRE(c.ok());
    FakeV4l2Device::shortNextFrame(1000);
    FakeV4l2Device::pushFrames(1);
    FakeV4l2Device::pushFrames(2);
    Frame f;
    CHECK(c.camera.acquire(1000, &f) == Status::kBadData);
    CHECK(contains(c.camera.lastError(), "short frame 0: bytesused 1000 of"));
    CHECK(c.camera.badFrames() == 1);
    long bad = -2;
    CHECK(acquireAndCheck(c.camera, 1, &bad) == Status::kOk);
    CHECK(bad == 0);
    CHECK(acquireAndCheck(c.camera, 2, &bad) == Status::kOk);
    CHECK(bad == 0);
    // The skipped buffer went back to the driver: the stream keeps all its buffers.
    CHECK(c.camera.bufferCount() == 4);
    FakeV4l2Device::pushFrames(4);
    for (std::uint32_t i = 3; i < 7; ++i) CHECK(acquireAndCheck(c.camera, i, &bad) == Status::kOk);
  }
}

TEST_CASE("a frame the driver flags V4L2_BUF_FLAG_ERROR is kBadData and skipped") {
  FakeV4l2Device::reset(cameraWith(V4L2_PIX_FMT_GREY));
  StreamingCamera c({320, 240, 0.0});
  REQUIRE(c.ok());
  FakeV4l2Device::errorFlagNextFrame();
  FakeV4l2Device::pushFrames(2);
  Frame f;
  CHECK(c.camera.acquire(1000, &f) == Status::kBadData);
  CHECK(contains(c.camera.lastError(), "frame 0 flagged V4L2_BUF_FLAG_ERROR"));
  long bad = -2;
  CHECK(acquireAndCheck(c.camera, 1, &bad) == Status::kOk);
  CHECK(bad == 0);
  CHECK(c.camera.badFrames() == 1);
}

TEST_CASE("libv4lconvert's route: libv4l2 drops a short frame itself; the port counts it as dropped") {
  FakeV4l2Device::reset(cameraWith(V4L2_PIX_FMT_UYVY));
  StreamingCamera c({320, 240, 0.0});
  REQUIRE(c.ok());
  FakeV4l2Device::pushFrames(1);
  long bad = -2;
  CHECK(acquireAndCheck(c.camera, 0, &bad) == Status::kOk);
  FakeV4l2Device::shortNextFrame(1000);
  FakeV4l2Device::pushFrames(1);
  FakeV4l2Device::pushFrames(1);
  CHECK(acquireAndCheck(c.camera, 2, &bad) == Status::kOk);  // frame 1 never reaches the port
  CHECK(bad == 0);
  CHECK(c.camera.badFrames() == 0);
  CHECK(c.camera.droppedFrames() == 1);  // seen as a gap in the driver's sequence
}
