// The synthetic camera allocates nothing: a 100-frame run with every switch
// and noise on, counted by the replaced allocator (SPEC §11, STYLE 7); nor
// does the start marker's detector over those frames.
#include <doctest/doctest.h>

#include <didslam/sim/synthetic_camera.hpp>
#include <didslam/square_marker.hpp>

#include <support/alloc_counter.hpp>

using namespace didslam;
using namespace didslam::sim;

namespace {
std::uint8_t g_buffer[424 * 240];
SquareMarkerDetector<float> g_detector;  // 12 KiB, static as firmware would hold it
}

TEST_CASE("port_sim: no heap allocation over a 100-frame run") {
  SyntheticCameraConfig c;
  c.frame_count = 100;
  c.trajectory = TrajectoryKind::kHandHeld;
  c.switches.moving_object = c.switches.repeated_pattern = c.switches.specular_flicker = true;
  c.noise_sigma = 2.0;
  const unsigned long before = test::allocationCount();
  SyntheticCamera cam(c, g_buffer, sizeof g_buffer);
  int frames = 0;
  Status last = Status::kOk;
  if (cam.open() == Status::kOk) {
    CameraFormat fmt;
    if (cam.configure(CameraRequest{}, &fmt) == Status::kOk && cam.start() == Status::kOk) {
      Frame frame;
      while ((last = cam.acquire(0, &frame)) == Status::kOk) {
        ++frames;
        if (cam.release() != Status::kOk) break;
      }
      ReferencePoint<double> ref[4];
      frames += 0 * cam.referencePoints(ref, 4);
      (void)cam.stop();
    }
    cam.close();
  }
  const unsigned long allocations = test::allocationCount() - before;
  CHECK(frames == 100);
  CHECK(last == Status::kEndOfStream);
  CHECK(allocations == 0ul);
}

TEST_CASE("the start marker's detector: no heap allocation over 100 frames, found or not") {
  SyntheticCameraConfig c;
  c.frame_count = 100;
  c.trajectory = TrajectoryKind::kHandHeld;
  c.switches.repeated_pattern = true;
  c.noise_sigma = 2.0;
  SyntheticCamera cam(c, g_buffer, sizeof g_buffer);
  CameraFormat fmt;
  REQUIRE(cam.open() == Status::kOk);
  REQUIRE(cam.configure(CameraRequest{}, &fmt) == Status::kOk);
  REQUIRE(cam.start() == Status::kOk);
  CameraModel<float> model;
  REQUIRE(model.init(castIntrinsics<float>(cam.intrinsics())) == Status::kOk);
  const unsigned long before = test::allocationCount();
  int found = 0, frames = 0;
  if (g_detector.init(model, SquareMarkerParams{}) == Status::kOk) {
    Frame frame;
    while (cam.acquire(0, &frame) == Status::kOk) {
      SquareMarkerDetection<float> d;
      found += g_detector.detect(frame.image, &d) == Status::kOk ? 1 : 0;
      ++frames;
      if (cam.release() != Status::kOk) break;
    }
  }
  const unsigned long allocations = test::allocationCount() - before;
  CHECK(frames == 100);
  CHECK(found > 0);
  CHECK(allocations == 0ul);
  (void)cam.stop();
  cam.close();
}
