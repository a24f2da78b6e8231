// Shared pieces of the V4L2 port tests: cameras the fake can be, and the
// pixel-by-pixel check of a delivered frame.
#pragma once

#include <linux/videodev2.h>
#include <time.h>

#include <cstdint>

#include <didslam/image.hpp>
#include <didslam/v4l2/v4l2_camera.hpp>

#include "fake_v4l2_device.hpp"

namespace didslam::test {

inline FakeCameraSpec cameraWith(std::uint32_t fourcc) {
  FakeCameraSpec s;
  s.formats[0] = FakeFormat{fourcc, {{640, 480}, {320, 240}, {160, 120}}, 3};
  s.format_count = 1;
  return s;
}

inline v4l2::V4l2Options fakeOptions(int buffers = 4) {
  v4l2::V4l2Options o;
  o.device = FakeCameraSpec{}.path;
  o.buffer_count = buffers;
  return o;
}

/// Pixels of the frame that differ from what the fake camera drew for this
/// sequence number (0 = the frame is exact).
inline long pixelMismatches(const Frame& f, std::uint32_t sequence) {
  long bad = 0;
  for (int y = 0; y < f.image.height; ++y)
    for (int x = 0; x < f.image.width; ++x)
      if (f.image.at(x, y) != fakePixel(sequence, x, y)) ++bad;
  return bad;
}

inline double secondsNow() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

/// open + configure + start on the fake; the statuses, in order, are checked by the caller.
struct StreamingCamera {
  v4l2::V4l2Camera camera;
  CameraFormat granted;
  Status open_status = Status::kBadState;
  Status configure_status = Status::kBadState;
  Status start_status = Status::kBadState;

  explicit StreamingCamera(const CameraRequest& request, int buffers = 4) : camera(fakeOptions(buffers)) {
    open_status = camera.open();
    if (open_status == Status::kOk) configure_status = camera.configure(request, &granted);
    if (configure_status == Status::kOk) start_status = camera.start();
  }
  bool ok() const { return start_status == Status::kOk; }
};

}  // namespace didslam::test
