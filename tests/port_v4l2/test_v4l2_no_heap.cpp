// The V4L2 port allocates nothing per frame: the allocation counter reads 0
// over many acquire/release cycles, timeouts and skipped frames, for each
// grey route (GREY view, YUYV copy, libv4lconvert's YUV 4:2:0).
#include <doctest/doctest.h>

#include <string>

#include "support/alloc_counter.hpp"
#include "v4l2_test_support.hpp"

using namespace didslam;
using namespace didslam::test;

TEST_CASE("no allocation per frame on any grey route") {
  for (const std::uint32_t fourcc :
       {std::uint32_t(V4L2_PIX_FMT_GREY), std::uint32_t(V4L2_PIX_FMT_YUYV), std::uint32_t(V4L2_PIX_FMT_UYVY)}) {
    CAPTURE(fourcc);
    FakeV4l2Device::reset(cameraWith(fourcc));
    StreamingCamera c({320, 240, 30.0});
    REQUIRE(c.ok());
    // One frame first: libv4lconvert sizes its conversion buffer on the
    // first frame it converts (once per stream, not per frame).
    FakeV4l2Device::pushFrames(1);
    Frame f;
    REQUIRE(c.camera.acquire(1000, &f) == Status::kOk);
    REQUIRE(c.camera.release() == Status::kOk);

    int not_ok = 0;
    long wrong_pixels = 0;
    const unsigned long before = allocationCount();
    for (std::uint32_t i = 1; i <= 100; ++i) {
      FakeV4l2Device::pushFrames(1);
      if (c.camera.acquire(1000, &f) != Status::kOk) {
        ++not_ok;
        continue;
      }
      wrong_pixels += pixelMismatches(f, i);
      if (c.camera.release() != Status::kOk) ++not_ok;
    }
    // The failure paths format their message into reserved storage.
    const Status timeout = c.camera.acquire(0, &f);
    FakeV4l2Device::shortNextFrame(10);
    FakeV4l2Device::pushFrames(1);
    const Status short_frame = c.camera.acquire(1000, &f);
    const unsigned long after = allocationCount();

    CHECK(not_ok == 0);
    CHECK(wrong_pixels == 0);
    CHECK(timeout == Status::kTimeout);
    // On libv4lconvert's route libv4l2 drops a frame it cannot convert
    // itself (test_v4l2_faults); the GREY and YUYV routes see the short bytesused.
    CHECK(short_frame == (fourcc == V4L2_PIX_FMT_UYVY ? Status::kTimeout : Status::kBadData));
    MESSAGE("short frame: " << std::string(toString(short_frame)) << " (" << c.camera.lastError() << "); allocations over 100 frames, a timeout and a short frame: " << (after - before));
    CHECK(after - before == 0);
  }
}
