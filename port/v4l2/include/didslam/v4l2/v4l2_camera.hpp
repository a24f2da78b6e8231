// V4l2Camera: a live Linux camera through libv4l2, behind the CameraPort
// contract (SPEC §12; issue 5 item 3).
//
// Mechanism only (STYLE 3): ioctls, mmap buffers and errno mapped to
// statuses. What to do when the camera is lost (wait and reopen, give up) is
// the application's policy; `didslam run --camera` and `didslam record` show
// one each.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <didslam/camera_port.hpp>

namespace didslam::v4l2 {

/// The most mmap buffers the port maps (a fixed table, no heap per frame).
inline constexpr int kMaxBuffers = 16;

struct V4l2Options {
  std::string device = "/dev/video0";  ///< path of the V4L2 capture node
  int buffer_count = 4;  ///< mmap buffers to request, 2..kMaxBuffers; the driver may grant more or fewer
};

/// How the camera's pixels become the grey frame delivered (after configure).
enum class GreySource : std::uint8_t {
  kNone,    ///< not configured
  kGrey,    ///< the camera delivers 8-bit grey (V4L2_PIX_FMT_GREY): a view of the mmap buffer
  kYuyv,    ///< the camera delivers YUYV 4:2:2: its Y samples are copied into a buffer of the port
  kYuv420,  ///< libv4lconvert turns what the camera delivers (RGB, Bayer, MJPEG, …) into
            ///< YUV 4:2:0; the frame is a view of its Y plane
};

/// Life cycle, order rules and the statuses they give are CameraPort's
/// (camera_port.hpp): kBadState for a call out of order (lastError() is not
/// touched, lastRefusal() says why), kDeviceLost sticky until close(). The
/// device is opened non-blocking; waits happen only in acquire(), in poll().
///
/// kDeviceLost here: the device vanished (ENODEV, ENXIO, EIO, a hang-up), is
/// held by another program (EBUSY), or failed in a way the port cannot
/// recover from; after close(), open() works again once the device is back
/// (replugged, freed). lastError() says which.
/// Per call, besides those two:
/// - open(): kOk; kInvalidArgument (empty device path, buffer_count not in
///   2..kMaxBuffers); kNotFound (no such file or device, or permission
///   denied — lastError() tells which); kUnsupportedFormat (the file is not a
///   V4L2 node, or not a video capture node with streaming I/O).
/// - configure(): kOk, *granted = the size the driver chose (its nearest to
///   the request; 0 keeps the current size) and the frame rate it reports
///   (0 when it reports none; a request of 0 keeps the current rate);
///   kInvalidArgument (CameraPort's cases, and only one of width/height
///   given); kUnsupportedFormat (the camera offers no format that becomes
///   grey: not GREY, not YUYV, nothing libv4lconvert converts — found at
///   VIDIOC_S_FMT, since libv4l2 lists its emulated formats whatever the
///   camera has; or an empty size). A size the camera lacks is not an error:
///   the driver's nearest is granted, so the caller compares *granted with
///   its request.
/// - start(): kOk (buffers requested, mapped once, queued; streaming on);
///   kUnsupportedFormat (the driver grants fewer than 2 buffers, or a buffer
///   smaller than a frame).
/// - acquire(timeout_ms, frame): kOk, *frame holds the next frame (grey
///   8-bit, valid until release(); time stamp = the driver's monotonic buffer
///   time in ns, or CLOCK_MONOTONIC at dequeue when the driver gives none,
///   made strictly increasing; sequence = the driver's frame counter);
///   kTimeout (nothing within timeout_ms; signals (EINTR) and empty dequeues
///   (EAGAIN) do not end the wait early; 0 looks without waiting); kBadData
///   (this frame was short (bytesused below one frame) or flagged
///   V4L2_BUF_FLAG_ERROR; its buffer is already requeued, badFrames() counts
///   it, the next acquire continues); kInvalidArgument (frame null,
///   timeout_ms < 0). Never kEndOfStream. On the kYuv420 route libv4l2
///   itself drops a frame libv4lconvert cannot convert (a short one, say):
///   it never reaches the port, and droppedFrames() counts it from the gap.
/// - release(): kOk (the buffer is queued again).
/// - stop(): kOk (streaming off, buffers unmapped and freed).
/// - close(): always succeeds, from any state; the destructor calls it.
///
/// No heap allocation per frame: buffers are mapped once in start(), the
/// YUYV copy buffer is sized in configure(), and lastError() reuses storage
/// reserved at construction.
class V4l2Camera final : public CameraPort {
 public:
  explicit V4l2Camera(const V4l2Options& options);
  ~V4l2Camera();
  V4l2Camera(const V4l2Camera&) = delete;
  V4l2Camera& operator=(const V4l2Camera&) = delete;

  /// One line about the last failure: the device, the call and the errno
  /// text with its name, e.g. "/dev/video0: VIDIOC_DQBUF: No such device
  /// (ENODEV)". Empty before any failure; not cleared by later successes.
  const std::string& lastError() const { return last_error_; }

  const V4l2Options& options() const { return options_; }
  /// After configure(): how grey is obtained, and the camera's own pixel
  /// format (fourcc) behind it.
  GreySource greySource() const { return grey_source_; }
  std::uint32_t cameraPixelFormat() const { return camera_fourcc_; }
  /// After start(): the buffers the driver granted.
  int bufferCount() const { return buffer_count_; }
  /// Frames skipped as kBadData since open().
  std::uint32_t badFrames() const { return bad_frames_; }
  /// Frames the driver dropped since start(), from gaps in its sequence numbers.
  std::uint32_t droppedFrames() const { return dropped_frames_; }

 private:
  Status doOpen() override;
  Status doConfigure(const CameraRequest& request, CameraFormat* granted) override;
  Status doStart() override;
  Status doAcquire(int timeout_ms, Frame* frame) override;
  Status doRelease() override;
  Status doStop() override;
  void doClose() override;

  struct MappedBuffer {
    void* start = nullptr;
    std::uint32_t length = 0;
  };

  Status fail(Status status, const char* call, int err);
  Status failText(Status status, const char* call, const char* text);
  Status lose(const char* call, int err);
  int xioctl(unsigned long request, void* arg);
  Status chooseGreySource();
  Status setFormat(int width, int height);
  Status setFrameRate(double fps);
  Status mapAndQueueBuffers();
  void unmapBuffers();
  void freeBuffers();

  V4l2Options options_;
  std::string last_error_;
  int fd_ = -1;
  bool streaming_ = false;  ///< STREAMON succeeded and no STREAMOFF since

  // Negotiated format.
  GreySource grey_source_ = GreySource::kNone;
  std::uint32_t camera_fourcc_ = 0;
  int width_ = 0;
  int height_ = 0;
  int bytes_per_line_ = 0;
  std::uint32_t min_bytes_ = 0;  ///< bytes one frame needs: below it a buffer is short
  double fps_ = 0.0;
  std::vector<std::uint8_t> grey_copy_;  ///< the Y samples of a YUYV frame

  // Streaming.
  MappedBuffer buffers_[kMaxBuffers];
  int buffer_count_ = 0;
  std::uint32_t held_index_ = 0;
  std::int64_t last_timestamp_ns_ = 0;
  bool have_sequence_ = false;
  std::uint32_t last_sequence_ = 0;
  std::uint32_t bad_frames_ = 0;
  std::uint32_t dropped_frames_ = 0;
};

}  // namespace didslam::v4l2
