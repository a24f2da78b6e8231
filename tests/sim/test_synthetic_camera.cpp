// SyntheticCamera: the CameraPort contract, buffers, time stamps, ground
// truth, and that the port delivers exactly what renderImage renders.
#include <doctest/doctest.h>

#include <didslam/sim/synthetic_camera.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "sim_test_support.hpp"

using namespace didslam;
using namespace didslam::sim;

namespace {

std::uint8_t g_buffer[test::kSimWidth * test::kSimHeight];
std::uint8_t g_expected[test::kSimWidth * test::kSimHeight];

SyntheticCameraConfig shortRun(int frames) {
  SyntheticCameraConfig c;
  c.frame_count = frames;
  return c;
}

}  // namespace

TEST_CASE("camera: calls out of order return kBadState and change nothing") {
  SyntheticCamera cam(shortRun(3), g_buffer, sizeof g_buffer);
  Frame frame;
  CameraFormat fmt;
  CHECK(cam.acquire(0, &frame) == Status::kBadState);
  CHECK(cam.release() == Status::kBadState);
  CHECK(cam.start() == Status::kBadState);
  CHECK(cam.stop() == Status::kBadState);
  CHECK(cam.configure(CameraRequest{}, &fmt) == Status::kBadState);
  REQUIRE(cam.open() == Status::kOk);
  CHECK(cam.open() == Status::kBadState);
  CHECK(cam.start() == Status::kBadState);  // not configured
  CHECK(cam.acquire(0, &frame) == Status::kBadState);
  REQUIRE(cam.configure(CameraRequest{}, &fmt) == Status::kOk);
  CHECK(fmt.width == 424);
  CHECK(fmt.height == 240);
  CHECK(fmt.fps == 15.0);
  CHECK(cam.acquire(0, &frame) == Status::kBadState);  // not started
  REQUIRE(cam.start() == Status::kOk);
  CHECK(cam.start() == Status::kBadState);
  CHECK(cam.configure(CameraRequest{}, &fmt) == Status::kBadState);  // while streaming
  CHECK(cam.release() == Status::kBadState);                         // nothing held
  REQUIRE(cam.acquire(0, &frame) == Status::kOk);
  CHECK(cam.acquire(0, &frame) == Status::kBadState);  // one frame at a time
  CHECK(cam.framesDelivered() == 1);
  REQUIRE(cam.release() == Status::kOk);
  CHECK(cam.release() == Status::kBadState);
  CHECK(cam.acquire(0, nullptr) == Status::kInvalidArgument);
  CHECK(cam.acquire(-1, &frame) == Status::kInvalidArgument);
  CHECK(cam.framesDelivered() == 1);

  // start after stop continues with the next frame.
  REQUIRE(cam.stop() == Status::kOk);
  CHECK(cam.acquire(0, &frame) == Status::kBadState);
  REQUIRE(cam.start() == Status::kOk);
  REQUIRE(cam.acquire(0, &frame) == Status::kOk);
  CHECK(frame.sequence == 1u);
  // stop while holding a frame releases it.
  REQUIRE(cam.stop() == Status::kOk);
  CHECK(cam.release() == Status::kBadState);
  REQUIRE(cam.start() == Status::kOk);
  REQUIRE(cam.acquire(0, &frame) == Status::kOk);
  CHECK(frame.sequence == 2u);
  REQUIRE(cam.release() == Status::kOk);
  // After the last frame: kEndOfStream, and again.
  CHECK(cam.acquire(0, &frame) == Status::kEndOfStream);
  CHECK(cam.acquire(0, &frame) == Status::kEndOfStream);
  CHECK(cam.release() == Status::kBadState);
  // close from any state; open rewinds.
  cam.close();
  CHECK(cam.start() == Status::kBadState);
  REQUIRE(cam.open() == Status::kOk);
  REQUIRE(cam.configure(CameraRequest{}, &fmt) == Status::kOk);
  REQUIRE(cam.start() == Status::kOk);
  REQUIRE(cam.acquire(0, &frame) == Status::kOk);
  CHECK(frame.sequence == 0u);
  cam.close();
}

TEST_CASE("camera: a missing or small buffer and bad configs are refused at open") {
  {
    SyntheticCamera cam(shortRun(2), nullptr, 0);
    CHECK(cam.open() == Status::kInvalidArgument);
  }
  {
    SyntheticCamera cam(shortRun(2), g_buffer, 424 * 240 - 1);
    CHECK(cam.open() == Status::kUnsupportedFormat);
    Frame frame;
    CHECK(cam.acquire(0, &frame) == Status::kBadState);  // still closed
  }
  SyntheticCameraConfig c = shortRun(2);
  c.fps = 0;
  CHECK(SyntheticCamera(c, g_buffer, sizeof g_buffer).open() == Status::kInvalidArgument);
  c = shortRun(0);
  CHECK(SyntheticCamera(c, g_buffer, sizeof g_buffer).open() == Status::kInvalidArgument);
  c = shortRun(2);
  c.width = kMaxRenderWidth + 1;
  CHECK(SyntheticCamera(c, g_buffer, sizeof g_buffer).open() == Status::kInvalidArgument);
  c = shortRun(2);
  c.noise_sigma = std::nan("");
  CHECK(SyntheticCamera(c, g_buffer, sizeof g_buffer).open() == Status::kInvalidArgument);
  c = shortRun(2);
  c.intrinsics = defaultIntrinsics(320, 240);  // not the configured size
  CHECK(SyntheticCamera(c, g_buffer, sizeof g_buffer).open() == Status::kInvalidArgument);
  c.intrinsics = defaultIntrinsics(424, 240);
  c.intrinsics.k1 = -0.9;  // folds over before the image corners
  CHECK(SyntheticCamera(c, g_buffer, sizeof g_buffer).open() == Status::kInvalidArgument);
}

TEST_CASE("camera: configure negotiates size and rate within the buffer") {
  SyntheticCamera cam(shortRun(2), g_buffer, sizeof g_buffer);
  REQUIRE(cam.open() == Status::kOk);
  CameraFormat fmt;
  CameraRequest big;
  big.width = 640;
  big.height = 480;
  CHECK(cam.configure(big, &fmt) == Status::kUnsupportedFormat);  // the buffer is 424x240
  CHECK(cam.configure(CameraRequest{}, nullptr) == Status::kInvalidArgument);
  CameraRequest mcu;  // the Cortex-M7 build's frame
  mcu.width = 320;
  mcu.height = 240;
  mcu.fps = 30;
  REQUIRE(cam.configure(mcu, &fmt) == Status::kOk);
  CHECK(fmt.width == 320);
  CHECK(fmt.height == 240);
  CHECK(fmt.fps == 30.0);
  CHECK(cam.intrinsics().width == 320);
  CHECK(cam.intrinsics().fx == doctest::Approx(320.0 * 320 / 424));
  CHECK(cam.frameTime(3) == 100000000);
  REQUIRE(cam.start() == Status::kOk);
  Frame frame;
  REQUIRE(cam.acquire(0, &frame) == Status::kOk);
  CHECK(frame.image.width == 320);
  CHECK(frame.image.stride == 320);
  ReferencePoint<double> ref[4];
  CHECK(cam.referencePoints(ref, 4) == 4);  // the marker is in view at this size too

  // A user calibration is for one size only.
  SyntheticCameraConfig c = shortRun(2);
  c.intrinsics = defaultIntrinsics(424, 240);
  c.intrinsics.fx = 330;
  SyntheticCamera fixed(c, g_buffer, sizeof g_buffer);
  REQUIRE(fixed.open() == Status::kOk);
  CHECK(fixed.configure(mcu, &fmt) == Status::kUnsupportedFormat);
  REQUIRE(fixed.configure(CameraRequest{}, &fmt) == Status::kOk);
  CHECK(fixed.intrinsics().fx == 330.0);
}

TEST_CASE("camera: frames are the renderer's images at the ground truth, stamped k / fps") {
  SyntheticCameraConfig c = shortRun(12);
  c.trajectory = TrajectoryKind::kHandHeld;
  c.switches.moving_object = c.switches.specular_flicker = true;
  c.noise_sigma = 2.0;
  c.seed = 77;
  SyntheticCamera cam(c, g_buffer, sizeof g_buffer);
  REQUIRE(cam.open() == Status::kOk);
  CameraFormat fmt;
  REQUIRE(cam.configure(CameraRequest{}, &fmt) == Status::kOk);
  REQUIRE(cam.start() == Status::kOk);
  Pose<double> T;
  CHECK(cam.groundTruth(-1, &T) == Status::kNotFound);
  CHECK(cam.groundTruth(12, &T) == Status::kNotFound);
  CHECK(cam.groundTruth(0, nullptr) == Status::kInvalidArgument);
  ReferencePoint<double> ref[4];
  CHECK(cam.referencePoints(ref, 2) == 2);
  CHECK(cam.referencePoints(nullptr, 4) == 0);
  for (int k = 0; k < 12; ++k) {
    Frame frame;
    REQUIRE(cam.acquire(100, &frame) == Status::kOk);
    CHECK(frame.sequence == std::uint32_t(k));
    CHECK(frame.timestamp_ns == std::llround(k * 1e9 / 15.0));
    CHECK(frame.timestamp_ns == cam.frameTime(k));
    CHECK(frame.image.data == g_buffer);
    CHECK(frame.image.stride == 424);
    REQUIRE(cam.groundTruth(k, &T) == Status::kOk);
    const Pose<double> expected = trajectoryPose(TrajectoryKind::kHandHeld, k / 15.0);
    CHECK((T.r_WC - expected.r_WC).norm() < 1e-9);  // t from the rounded ns stamp
    CHECK((T.q_WC - expected.q_WC).norm() < 1e-9);
    RenderOptions o;
    o.noise_sigma = 2.0f;
    o.noise_seed = 77;
    o.frame_index = std::uint32_t(k);
    REQUIRE(renderImage(cam.scene(), cam.scene().frameState(std::uint32_t(k), double(cam.frameTime(k)) * 1e-9),
                        cam.intrinsics(), T, MutableGreyImageView{g_expected, 424, 240, 424}, o) == Status::kOk);
    CHECK(std::memcmp(frame.image.data, g_expected, sizeof g_expected) == 0);
    REQUIRE(cam.release() == Status::kOk);
  }
  Frame frame;
  CHECK(cam.acquire(0, &frame) == Status::kEndOfStream);
}

TEST_CASE("camera: two cameras with the same config deliver bit-identical sequences") {
  static std::uint8_t other[424 * 240];
  SyntheticCameraConfig c = shortRun(20);
  c.switches.moving_object = c.switches.repeated_pattern = c.switches.specular_flicker = true;
  c.noise_sigma = 1.5;
  c.seed = 5;
  SyntheticCamera a(c, g_buffer, sizeof g_buffer), b(c, other, sizeof other);
  c.seed = 6;
  SyntheticCamera d(c, g_expected, sizeof g_expected);
  CameraFormat fmt;
  for (SyntheticCamera* cam : {&a, &b, &d}) {
    REQUIRE(cam->open() == Status::kOk);
    REQUIRE(cam->configure(CameraRequest{}, &fmt) == Status::kOk);
    REQUIRE(cam->start() == Status::kOk);
  }
  int identical = 0, differ = 0;
  for (int k = 0; k < 20; ++k) {
    Frame fa, fb, fd;
    REQUIRE(a.acquire(0, &fa) == Status::kOk);
    REQUIRE(b.acquire(0, &fb) == Status::kOk);
    REQUIRE(d.acquire(0, &fd) == Status::kOk);
    identical += std::memcmp(fa.image.data, fb.image.data, 424 * 240) == 0;
    differ += std::memcmp(fa.image.data, fd.image.data, 424 * 240) != 0;
    CHECK(fa.timestamp_ns == fb.timestamp_ns);
    REQUIRE(a.release() == Status::kOk);
    REQUIRE(b.release() == Status::kOk);
    REQUIRE(d.release() == Status::kOk);
  }
  CHECK(identical == 20);
  CHECK(differ == 20);
}

TEST_CASE("camera: a shake turns the ground truth by its angle on its frames only, and open checks it") {
  SyntheticCameraConfig c = shortRun(12);
  c.shake.frame = 5;
  c.shake.degrees = 30.0;
  c.shake.frames = 3;  // turned on frames 5, 6, 7; back on 8
  SyntheticCamera cam(c, g_buffer, sizeof g_buffer);
  REQUIRE(cam.open() == Status::kOk);
  for (int k = 0; k < 12; ++k) {
    Pose<double> T, plain = trajectoryPose(TrajectoryKind::kRail, double(cam.frameTime(k)) * 1e-9);
    REQUIRE(cam.groundTruth(k, &T) == Status::kOk);
    CHECK((T.r_WC - plain.r_WC).norm() < 1e-12);  // a pure rotation: the centre stays
    // The relative rotation plain^-1 * T is 30 degrees about the camera's y axis.
    const Mat3<double> R = rotationMatrix<double>(plain.q_WC).transpose() * rotationMatrix<double>(T.q_WC);
    const double angle_deg = std::acos(std::min(1.0, 0.5 * (R.trace() - 1.0))) * 180.0 / 3.141592653589793;
    const bool turned = k >= 5 && k < 8;
    CHECK(angle_deg == doctest::Approx(turned ? 30.0 : 0.0).epsilon(1e-9));
    if (turned) CHECK(R(0, 2) == doctest::Approx(std::sin(30.0 * 3.141592653589793 / 180.0)));
  }
  SyntheticCameraConfig stays = c;
  stays.shake.frames = 0;  // stays turned to the end
  SyntheticCamera turned(stays, g_buffer, sizeof g_buffer);
  REQUIRE(turned.open() == Status::kOk);
  Pose<double> T0, T11;
  REQUIRE(turned.groundTruth(11, &T11) == Status::kOk);
  T0 = trajectoryPose(TrajectoryKind::kRail, double(turned.frameTime(11)) * 1e-9);
  CHECK(std::fabs(std::fabs(T11.q_WC.dot(T0.q_WC)) - std::cos(15.0 * 3.141592653589793 / 180.0)) < 1e-9);
  for (double bad : {181.0, -200.0, std::nan("")}) {
    SyntheticCameraConfig b = c;
    b.shake.degrees = bad;
    SyntheticCamera cb(b, g_buffer, sizeof g_buffer);
    CHECK(cb.open() == Status::kInvalidArgument);
  }
  SyntheticCameraConfig b = c;
  b.shake.frames = -1;
  SyntheticCamera cb(b, g_buffer, sizeof g_buffer);
  CHECK(cb.open() == Status::kInvalidArgument);
}
