// A user-space fake V4L2 capture device beneath the real libv4l2 (tests only;
// see ../shared/RECIPES.md, "V4L2 without a camera").
//
// libv4l2 reaches the kernel only through libc's syscall() (SYS_openat /
// SYS_open, SYS_ioctl, SYS_mmap / SYS_mmap2, SYS_close). A test binary that
// links fake_v4l2_device.cpp defines syscall() itself: calls on the fake's
// path and fd are answered here, every other call goes on to libc's. The fd
// handed out is a real eventfd that holds one count per finished buffer, so
// the port's poll() is the kernel's own; buffers live in a real memfd, so
// mmap is the kernel's too, and libv4lconvert really converts what it reads.
//
// One fake per process (syscall() is global). Frames are produced when the
// test asks (pushFrames), into the buffers the application has queued, in
// order; faults are injected at the next VIDIOC_DQBUF. Thread-safe: a test
// may unplug or push frames from another thread while the port waits.
#pragma once

#include <cstdint>

namespace didslam::test {

/// One pixel format the fake camera offers, with its discrete sizes.
struct FakeFormat {
  std::uint32_t fourcc = 0;
  int sizes[4][2] = {};  ///< {width, height}
  int size_count = 0;
};

/// What the fake camera is.
struct FakeCameraSpec {
  const char* path = "/dev/didslam-fake-video0";
  FakeFormat formats[4];
  int format_count = 0;
  int fps_choices[4] = {15, 30, 0, 0};  ///< discrete frame rates; fps_count 0: no S_PARM support
  int fps_count = 2;
  /// Node capabilities (device_caps). Default: capture with streaming I/O.
  std::uint32_t capabilities = 0x00000001u | 0x04000000u;  // V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING
  int grey_row_padding = 0;  ///< extra bytes per GREY row (bytesperline = width + padding)
  int max_buffers = 8;
  bool driver_timestamps = true;  ///< buffers carry a monotonic time stamp (else 0)
};

/// Counters the tests read.
struct FakeStats {
  int opens = 0;
  int dqbuf_calls = 0;
  int eagain_returned = 0;  ///< DQBUF answered EAGAIN (nothing ready, or injected)
  int frames_produced = 0;
  int buffers_requested = 0;  ///< count granted by the last REQBUFS
  bool streaming = false;
  bool open = false;
};

/// The grey value of pixel (x, y) of the frame with this sequence number:
/// what the port must deliver. Different in every frame and every column.
std::uint8_t fakePixel(std::uint32_t sequence, int x, int y);

/// Controls of the one fake device.
class FakeV4l2Device {
 public:
  /// Installs a camera (closes nothing the application holds: call between tests).
  static void reset(const FakeCameraSpec& spec);
  static FakeCameraSpec defaultSpec();  ///< GREY and YUYV at 640x480 and 320x240

  /// The camera "captures" n more frames, each into the oldest buffer the
  /// application has queued (now, or as soon as one is queued).
  static void pushFrames(int n);
  /// The next `count` VIDIOC_DQBUF calls fail with err (EAGAIN, EINTR, EIO…)
  /// before any buffer is looked at.
  static void injectDqbufErrno(int err, int count);
  /// The next frame produced reports this bytesused (a short frame).
  static void shortNextFrame(std::uint32_t bytesused);
  /// The next frame produced carries V4L2_BUF_FLAG_ERROR.
  static void errorFlagNextFrame();
  /// The node vanishes: open gives ENOENT, every call on an open fd ENODEV,
  /// and a waiting poll() wakes up.
  static void unplug();
  static void replug();
  /// open() answers EBUSY (a single-open driver already in use).
  static void setBusyAtOpen(bool busy);
  /// S_FMT and REQBUFS answer EBUSY (another program streams from it).
  static void setBusyStreaming(bool busy);
  static FakeStats stats();
};

}  // namespace didslam::test
