// V4l2Camera against the fake device: format negotiation (GREY, YUYV,
// libv4lconvert's route), sizes and rates, frames checked pixel by pixel,
// the life-cycle order, and cameras that do not exist, are not cameras, or
// are busy.
#include <doctest/doctest.h>

#include <string>

#include "v4l2_test_support.hpp"

using namespace didslam;
using namespace didslam::test;
using didslam::v4l2::GreySource;
using didslam::v4l2::V4l2Camera;

namespace {

bool contains(const std::string& s, const char* part) { return s.find(part) != std::string::npos; }

// Acquires n frames, checking each one's sequence and every pixel; returns
// the number of frames that were not exact.
int streamAndCheck(V4l2Camera& camera, int n, std::uint32_t first_sequence) {
  FakeV4l2Device::pushFrames(n);
  int wrong = 0;
  std::int64_t last_stamp = 0;
  for (int i = 0; i < n; ++i) {
    Frame f;
    const Status s = camera.acquire(1000, &f);
    if (s != Status::kOk) {
      ++wrong;
      continue;
    }
    if (f.sequence != first_sequence + std::uint32_t(i) || pixelMismatches(f, f.sequence) != 0 ||
        f.timestamp_ns <= last_stamp)
      ++wrong;
    last_stamp = f.timestamp_ns;
    if (camera.release() != Status::kOk) ++wrong;
  }
  return wrong;
}

}  // namespace

TEST_CASE("a GREY camera is taken as is and its frames arrive exact") {
  FakeV4l2Device::reset(FakeV4l2Device::defaultSpec());  // offers YUYV first, then GREY
  StreamingCamera c({320, 240, 30.0});
  REQUIRE(c.ok());
  CHECK(c.granted.width == 320);
  CHECK(c.granted.height == 240);
  CHECK(c.granted.fps == doctest::Approx(30.0));
  CHECK(c.camera.greySource() == GreySource::kGrey);
  CHECK(c.camera.cameraPixelFormat() == V4L2_PIX_FMT_GREY);
  CHECK(c.camera.bufferCount() == 4);
  CHECK(streamAndCheck(c.camera, 12, 0) == 0);  // three rounds through the four buffers
  CHECK(c.camera.stop() == Status::kOk);
  // start may follow stop; drivers count frames from 0 in each stream.
  INFO(c.camera.lastError());
  REQUIRE(c.camera.start() == Status::kOk);
  CHECK(streamAndCheck(c.camera, 3, 0) == 0);
  c.camera.close();
  CHECK_FALSE(FakeV4l2Device::stats().open);
}

TEST_CASE("GREY rows with padding: the view's stride is the driver's bytesperline") {
  FakeCameraSpec spec = cameraWith(V4L2_PIX_FMT_GREY);
  spec.grey_row_padding = 64;
  FakeV4l2Device::reset(spec);
  StreamingCamera c({160, 120, 0.0});
  REQUIRE(c.ok());
  FakeV4l2Device::pushFrames(1);
  Frame f;
  REQUIRE(c.camera.acquire(1000, &f) == Status::kOk);
  CHECK(f.image.width == 160);
  CHECK(f.image.stride == 160 + 64);
  CHECK(pixelMismatches(f, 0) == 0);
  CHECK(c.camera.release() == Status::kOk);
}

TEST_CASE("a YUYV-only camera: the Y samples are copied out, chroma ignored") {
  FakeV4l2Device::reset(cameraWith(V4L2_PIX_FMT_YUYV));
  StreamingCamera c({640, 480, 15.0});
  REQUIRE(c.ok());
  CHECK(c.camera.greySource() == GreySource::kYuyv);
  CHECK(c.camera.cameraPixelFormat() == V4L2_PIX_FMT_YUYV);
  FakeV4l2Device::pushFrames(1);
  Frame f;
  REQUIRE(c.camera.acquire(1000, &f) == Status::kOk);
  CHECK(f.image.width == 640);
  CHECK(f.image.height == 480);
  CHECK(f.image.stride == 640);
  CHECK(pixelMismatches(f, 0) == 0);
  CHECK(c.camera.release() == Status::kOk);
  CHECK(streamAndCheck(c.camera, 6, 1) == 0);
}

TEST_CASE("a camera that offers neither GREY nor YUYV: libv4lconvert makes YUV 4:2:0, its Y plane is the frame") {
  // UYVY -> YU12 in libv4lconvert copies the Y samples unchanged, so the
  // result can be checked exactly.
  FakeV4l2Device::reset(cameraWith(V4L2_PIX_FMT_UYVY));
  StreamingCamera c({320, 240, 30.0});
  REQUIRE(c.ok());
  CHECK(c.camera.greySource() == GreySource::kYuv420);
  CHECK(c.granted.width == 320);
  CHECK(c.granted.height == 240);
  CHECK(streamAndCheck(c.camera, 8, 0) == 0);
}

TEST_CASE("a camera libv4lconvert cannot turn into grey: kUnsupportedFormat, naming what it offers") {
  FakeV4l2Device::reset(cameraWith(V4L2_PIX_FMT_H264));
  V4l2Camera camera(fakeOptions());
  REQUIRE(camera.open() == Status::kOk);
  CameraFormat granted;
  CHECK(camera.configure({320, 240, 0.0}, &granted) == Status::kUnsupportedFormat);
  INFO(camera.lastError());
  // libv4l2 lists its emulated formats whatever the camera offers, so the
  // refusal comes when libv4lconvert is asked for YUV 4:2:0 from H264.
  CHECK(camera.lastError() ==
        "/dev/didslam-fake-video0: VIDIOC_S_FMT: asked libv4lconvert for 'YU12', the camera gives 'H264', which it "
        "cannot convert");
  CHECK(camera.greySource() == GreySource::kNone);
  CHECK(camera.start() == Status::kBadState);  // still unconfigured
}

TEST_CASE("a size the camera lacks: the driver's nearest size is granted and reported") {
  FakeV4l2Device::reset(cameraWith(V4L2_PIX_FMT_GREY));
  V4l2Camera camera(fakeOptions());
  REQUIRE(camera.open() == Status::kOk);
  CameraFormat granted;
  REQUIRE(camera.configure({300, 200, 0.0}, &granted) == Status::kOk);
  CHECK(granted.width == 320);
  CHECK(granted.height == 240);
  REQUIRE(camera.configure({4000, 3000, 0.0}, &granted) == Status::kOk);
  CHECK(granted.width == 640);
  CHECK(granted.height == 480);
  // 0 x 0 keeps the current size.
  REQUIRE(camera.configure({0, 0, 0.0}, &granted) == Status::kOk);
  CHECK(granted.width == 640);
  REQUIRE(camera.start() == Status::kOk);
  FakeV4l2Device::pushFrames(1);
  Frame f;
  REQUIRE(camera.acquire(1000, &f) == Status::kOk);
  CHECK(f.image.width == 640);
  CHECK(f.image.height == 480);
  CHECK(pixelMismatches(f, 0) == 0);
  CHECK(camera.release() == Status::kOk);
}

TEST_CASE("frame rate: the nearest the driver has, the current one for 0, and 0 when it has no control") {
  FakeV4l2Device::reset(cameraWith(V4L2_PIX_FMT_GREY));  // 15 or 30 fps, 15 at power-on
  {
    V4l2Camera camera(fakeOptions());
    REQUIRE(camera.open() == Status::kOk);
    CameraFormat g;
    REQUIRE(camera.configure({320, 240, 0.0}, &g) == Status::kOk);
    CHECK(g.fps == doctest::Approx(15.0));
    REQUIRE(camera.configure({320, 240, 29.97}, &g) == Status::kOk);
    CHECK(g.fps == doctest::Approx(30.0));
    REQUIRE(camera.configure({320, 240, 20.0}, &g) == Status::kOk);
    CHECK(g.fps == doctest::Approx(15.0));
  }
  FakeCameraSpec spec = cameraWith(V4L2_PIX_FMT_GREY);
  spec.fps_count = 0;
  FakeV4l2Device::reset(spec);
  V4l2Camera camera(fakeOptions());
  REQUIRE(camera.open() == Status::kOk);
  CameraFormat g;
  REQUIRE(camera.configure({320, 240, 30.0}, &g) == Status::kOk);
  CHECK(g.fps == 0.0);
}

TEST_CASE("bad requests are kInvalidArgument and change nothing") {
  FakeV4l2Device::reset(cameraWith(V4L2_PIX_FMT_GREY));
  V4l2Camera camera(fakeOptions());
  REQUIRE(camera.open() == Status::kOk);
  CameraFormat g;
  CHECK(camera.configure({320, 0, 0.0}, &g) == Status::kInvalidArgument);
  CHECK(camera.configure({-320, -240, 0.0}, &g) == Status::kInvalidArgument);
  CHECK(camera.configure({320, 240, -1.0}, &g) == Status::kInvalidArgument);
  CHECK(camera.configure({320, 240, 0.0}, nullptr) == Status::kInvalidArgument);
  CHECK(camera.greySource() == GreySource::kNone);
  REQUIRE(camera.configure({320, 240, 0.0}, &g) == Status::kOk);
  REQUIRE(camera.start() == Status::kOk);
  Frame f;
  CHECK(camera.acquire(-1, &f) == Status::kInvalidArgument);
  CHECK(camera.acquire(10, nullptr) == Status::kInvalidArgument);

  V4l2Camera one_buffer(fakeOptions(1));
  CHECK(one_buffer.open() == Status::kInvalidArgument);
  v4l2::V4l2Options empty;
  empty.device = "";
  V4l2Camera no_path(empty);
  CHECK(no_path.open() == Status::kInvalidArgument);
}

TEST_CASE("calls out of order are kBadState") {
  FakeV4l2Device::reset(cameraWith(V4L2_PIX_FMT_GREY));
  V4l2Camera camera(fakeOptions());
  Frame f;
  CameraFormat g;
  CHECK(camera.configure({320, 240, 0.0}, &g) == Status::kBadState);
  CHECK(camera.start() == Status::kBadState);
  CHECK(camera.acquire(0, &f) == Status::kBadState);
  CHECK(camera.release() == Status::kBadState);
  CHECK(camera.stop() == Status::kBadState);
  REQUIRE(camera.open() == Status::kOk);
  CHECK(camera.open() == Status::kBadState);
  CHECK(camera.start() == Status::kBadState);
  REQUIRE(camera.configure({320, 240, 0.0}, &g) == Status::kOk);
  CHECK(camera.acquire(0, &f) == Status::kBadState);
  REQUIRE(camera.start() == Status::kOk);
  CHECK(camera.start() == Status::kBadState);
  CHECK(camera.configure({320, 240, 0.0}, &g) == Status::kBadState);
  CHECK(camera.release() == Status::kBadState);
  FakeV4l2Device::pushFrames(2);
  REQUIRE(camera.acquire(1000, &f) == Status::kOk);
  Frame second;
  CHECK(camera.acquire(1000, &second) == Status::kBadState);  // one frame held at a time
  CHECK(camera.release() == Status::kOk);
  CHECK(camera.release() == Status::kBadState);
  // The first frame's contents were not disturbed by the refused call.
  REQUIRE(camera.acquire(1000, &second) == Status::kOk);
  CHECK(second.sequence == 1);
  // stop with a frame held takes it back; configure is then allowed again.
  CHECK(camera.stop() == Status::kOk);
  INFO(camera.lastError());
  CHECK(camera.configure({160, 120, 0.0}, &g) == Status::kOk);
  CHECK(g.width == 160);
  camera.close();
  camera.close();  // close is always allowed
  CHECK(camera.open() == Status::kOk);
}

TEST_CASE("buffer count: what was asked, or what the driver grants") {
  FakeCameraSpec spec = cameraWith(V4L2_PIX_FMT_GREY);
  spec.max_buffers = 3;
  FakeV4l2Device::reset(spec);
  {
    StreamingCamera c({320, 240, 0.0}, 2);
    REQUIRE(c.ok());
    CHECK(c.camera.bufferCount() == 2);
    CHECK(FakeV4l2Device::stats().buffers_requested == 2);
    CHECK(streamAndCheck(c.camera, 5, 0) == 0);
  }
  StreamingCamera c({320, 240, 0.0}, 8);
  REQUIRE(c.ok());
  CHECK(c.camera.bufferCount() == 3);
  CHECK(streamAndCheck(c.camera, 7, 0) == 0);
}

TEST_CASE("time stamps: the driver's when it gives them, else the clock at dequeue; always increasing") {
  FakeCameraSpec spec = cameraWith(V4L2_PIX_FMT_GREY);
  spec.driver_timestamps = false;
  FakeV4l2Device::reset(spec);
  StreamingCamera c({160, 120, 0.0});
  REQUIRE(c.ok());
  const double before = secondsNow();
  CHECK(streamAndCheck(c.camera, 6, 0) == 0);  // checks strictly increasing stamps
  FakeV4l2Device::pushFrames(1);
  Frame f;
  REQUIRE(c.camera.acquire(1000, &f) == Status::kOk);
  CHECK(double(f.timestamp_ns) * 1e-9 >= before);
  CHECK(double(f.timestamp_ns) * 1e-9 <= secondsNow());
  CHECK(c.camera.release() == Status::kOk);
}

TEST_CASE("a camera that does not exist: kNotFound naming the device and the reason") {
  FakeV4l2Device::reset(cameraWith(V4L2_PIX_FMT_GREY));
  v4l2::V4l2Options o;
  o.device = "/dev/didslam-no-such-video7";
  V4l2Camera camera(o);
  CHECK(camera.open() == Status::kNotFound);
  CHECK(camera.lastError() == "/dev/didslam-no-such-video7: open: No such file or directory (ENOENT)");
}

TEST_CASE("a file that is not a V4L2 node, and a node that cannot capture: kUnsupportedFormat") {
  FakeV4l2Device::reset(cameraWith(V4L2_PIX_FMT_GREY));
  v4l2::V4l2Options o;
  o.device = "/dev/null";
  V4l2Camera null_device(o);
  CHECK(null_device.open() == Status::kUnsupportedFormat);
  CHECK(contains(null_device.lastError(), "/dev/null: open:"));
  // ENOTTY from the kernel; qemu-user answers ENOSYS for an ioctl it does not know.
  CHECK((contains(null_device.lastError(), "(ENOTTY): not a V4L2 device") ||
         contains(null_device.lastError(), "(ENOSYS): not a V4L2 device")));

  FakeCameraSpec spec = cameraWith(V4L2_PIX_FMT_GREY);
  spec.capabilities = V4L2_CAP_VIDEO_OUTPUT | V4L2_CAP_STREAMING;
  FakeV4l2Device::reset(spec);
  V4l2Camera output(fakeOptions());
  CHECK(output.open() == Status::kUnsupportedFormat);
  CHECK(contains(output.lastError(), "not a video capture node with streaming I/O"));
  CHECK_FALSE(FakeV4l2Device::stats().open);  // the port closed what it opened
}

TEST_CASE("a busy camera: a clear status and message, and it works once freed") {
  FakeV4l2Device::reset(cameraWith(V4L2_PIX_FMT_GREY));
  SUBCASE("busy at open (a single-open driver in use)") {
    FakeV4l2Device::setBusyAtOpen(true);
    V4l2Camera camera(fakeOptions());
    CHECK(camera.open() == Status::kDeviceLost);
    CHECK(camera.lastError() ==
          "/dev/didslam-fake-video0: open: Device or resource busy (EBUSY): another program is using the camera");
    FakeV4l2Device::setBusyAtOpen(false);
    CHECK(camera.open() == Status::kOk);
  }
  SUBCASE("busy when setting the format (another program streams)") {
    FakeV4l2Device::setBusyStreaming(true);
    V4l2Camera camera(fakeOptions());
    REQUIRE(camera.open() == Status::kOk);
    CameraFormat g;
    CHECK(camera.configure({320, 240, 0.0}, &g) == Status::kDeviceLost);
    CHECK(camera.lastError() ==
          "/dev/didslam-fake-video0: VIDIOC_S_FMT: Device or resource busy (EBUSY): another program is using the "
          "camera");
    CHECK(camera.start() == Status::kDeviceLost);  // sticky until close
    camera.close();
    FakeV4l2Device::setBusyStreaming(false);
    REQUIRE(camera.open() == Status::kOk);
    REQUIRE(camera.configure({320, 240, 0.0}, &g) == Status::kOk);
    REQUIRE(camera.start() == Status::kOk);
    CHECK(streamAndCheck(camera, 2, 0) == 0);
  }
  SUBCASE("a second user of the same device") {
    V4l2Camera first(fakeOptions());
    REQUIRE(first.open() == Status::kOk);
    V4l2Camera second(fakeOptions());
    CHECK(second.open() == Status::kDeviceLost);
    CHECK(contains(second.lastError(), "another program is using the camera"));
  }
}
