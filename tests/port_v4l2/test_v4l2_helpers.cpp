// The V4L2 port's private helpers: grey routes (bytes a frame needs, the
// YUYV luma copy) and errno -> status and message.
#include <doctest/doctest.h>

#include <linux/videodev2.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "device_error.hpp"
#include "grey_conversion.hpp"

using namespace didslam;
using namespace didslam::v4l2;

TEST_CASE("bytes one frame needs: the last row ends at bytesperline * (h - 1) + width * bpp") {
  CHECK(greyBytesNeeded(V4L2_PIX_FMT_GREY, 320, 320, 240) == 320u * 240u);
  CHECK(greyBytesNeeded(V4L2_PIX_FMT_GREY, 384, 320, 240) == 384u * 239u + 320u);
  CHECK(greyBytesNeeded(V4L2_PIX_FMT_YUYV, 640, 320, 240) == 640u * 240u);
  CHECK(greyBytesNeeded(V4L2_PIX_FMT_YUV420, 320, 320, 240) == 320u * 240u);  // the Y plane only
  CHECK(greyBytesNeeded(V4L2_PIX_FMT_GREY, 0, 320, 240) == 0u);
  CHECK(lumaBytesPerPixel(V4L2_PIX_FMT_MJPEG) == 0);
}

TEST_CASE("YUYV luma copy takes every even byte of each row, honouring the row pitch") {
  // 3 x 2 pixels, rows 8 bytes apart (2 bytes of padding).
  const std::uint8_t yuyv[16] = {10, 1, 11, 2, 12, 3, 0xEE, 0xEE,  //
                                 20, 4, 21, 5, 22, 6, 0xEE, 0xEE};
  std::uint8_t grey[6] = {};
  copyYuyvLuma(yuyv, 8, 3, 2, grey);
  const std::uint8_t expected[6] = {10, 11, 12, 20, 21, 22};
  CHECK(std::memcmp(grey, expected, 6) == 0);
}

TEST_CASE("errno -> status: at open and on an open device") {
  CHECK(statusOfErrno(ENOENT, ErrnoContext::kOpen) == Status::kNotFound);
  CHECK(statusOfErrno(EACCES, ErrnoContext::kOpen) == Status::kNotFound);
  CHECK(statusOfErrno(ENOTTY, ErrnoContext::kOpen) == Status::kUnsupportedFormat);
  CHECK(statusOfErrno(EBUSY, ErrnoContext::kOpen) == Status::kDeviceLost);
  CHECK(statusOfErrno(EINVAL, ErrnoContext::kDevice) == Status::kUnsupportedFormat);
  CHECK(statusOfErrno(ENODEV, ErrnoContext::kDevice) == Status::kDeviceLost);
  CHECK(statusOfErrno(EIO, ErrnoContext::kDevice) == Status::kDeviceLost);
  CHECK(statusOfErrno(EBUSY, ErrnoContext::kDevice) == Status::kDeviceLost);
}

TEST_CASE("messages: one line naming device, call and errno, with a hint, truncated safely") {
  char out[128];
  std::size_t n = formatErrno(out, sizeof out, "/dev/video3", "open", EACCES, ErrnoContext::kOpen);
  CHECK(std::string(out) ==
        "/dev/video3: open: Permission denied (EACCES): no permission (is the user in group 'video'?)");
  CHECK(n == std::strlen(out));
  n = formatErrno(out, sizeof out, "/dev/video3", "VIDIOC_DQBUF", ENODEV, ErrnoContext::kDevice);
  CHECK(std::string(out) == "/dev/video3: VIDIOC_DQBUF: No such device (ENODEV): the camera was unplugged");
  n = formatErrno(out, sizeof out, "/dev/video3", "open", ENODEV, ErrnoContext::kOpen);
  CHECK(std::string(out) == "/dev/video3: open: No such device (ENODEV)");
  char tiny[12];
  n = formatErrno(tiny, sizeof tiny, "/dev/video3", "open", ENOENT, ErrnoContext::kOpen);
  CHECK(n == sizeof tiny - 1);
  CHECK(std::string(tiny) == "/dev/video3");
  n = formatText(out, sizeof out, "/dev/v", "start", "not configured");
  CHECK(std::string(out) == "/dev/v: start: not configured");
  CHECK(std::strchr(out, '\n') == nullptr);
}

TEST_CASE("fourcc text, with unprintable bytes replaced") {
  char t[5];
  fourccText(V4L2_PIX_FMT_YUYV, t);
  CHECK(std::string(t) == "YUYV");
  fourccText(0x00313259u, t);
  CHECK(std::string(t) == "Y21?");
}
