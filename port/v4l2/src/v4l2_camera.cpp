// V4l2Camera: the ioctl sequence of V4L2 mmap streaming through libv4l2
// (open, VIDIOC_ENUM_FMT/S_FMT/S_PARM, REQBUFS/QUERYBUF/mmap/QBUF/STREAMON,
// poll + DQBUF, QBUF, STREAMOFF) and errno mapped to the CameraPort statuses.
//
// The node is opened O_NONBLOCK, so VIDIOC_DQBUF never blocks: the only wait
// is poll(), which gets the time left until the caller's deadline. libv4l2
// does not wrap poll; it works on the fd directly.
#include <didslam/v4l2/v4l2_camera.hpp>

#include <fcntl.h>
#include <libv4l2.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/mman.h>
#include <time.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "device_error.hpp"
#include "grey_conversion.hpp"

namespace didslam::v4l2 {

namespace {

// Room for the longest message: a device path of a few dozen characters, the
// call name, the errno text and a hint. Longer paths are truncated.
constexpr std::size_t kMessageCapacity = 256;

std::int64_t monotonicNowNs() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return std::int64_t(t.tv_sec) * 1000000000 + std::int64_t(t.tv_nsec);
}

// ENUM_FMT stops at the first index the driver refuses; no real camera
// lists this many formats, and a bound keeps a misbehaving driver finite.
constexpr std::uint32_t kMaxFormatsEnumerated = 64;

}  // namespace

V4l2Camera::V4l2Camera(const V4l2Options& options) : options_(options) {
  // lastError() is written on failing frames too: reserve once so that
  // assigning a message never allocates (messages are clamped to this size).
  last_error_.reserve(kMessageCapacity);
}

V4l2Camera::~V4l2Camera() { close(); }

Status V4l2Camera::fail(Status status, const char* call, int err) {
  char message[kMessageCapacity];
  const std::size_t n = formatErrno(message, sizeof message, options_.device.c_str(), call, err,
                                    fd_ >= 0 ? ErrnoContext::kDevice : ErrnoContext::kOpen);
  last_error_.assign(message, n);
  return status;
}

Status V4l2Camera::failText(Status status, const char* call, const char* text) {
  char message[kMessageCapacity];
  const std::size_t n = formatText(message, sizeof message, options_.device.c_str(), call, text);
  last_error_.assign(message, n);
  return status;
}

Status V4l2Camera::lose(const char* call, int err) { return fail(Status::kDeviceLost, call, err); }

int V4l2Camera::xioctl(unsigned long request, void* arg) {
  // A signal may interrupt any ioctl; it is not a failure of the device.
  int r;
  do {
    r = v4l2_ioctl(fd_, request, arg);
  } while (r == -1 && errno == EINTR);
  return r;
}

// ---------------------------------------------------------------- open

Status V4l2Camera::doOpen() {
  if (options_.device.empty()) return failText(Status::kInvalidArgument, "open", "empty device path");
  if (options_.buffer_count < 2 || options_.buffer_count > kMaxBuffers)
    return failText(Status::kInvalidArgument, "open", "buffer_count must be in 2..16");

  int fd;
  do {
    fd = v4l2_open(options_.device.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  } while (fd == -1 && errno == EINTR);
  if (fd == -1) {
    const int err = errno;
    return fail(statusOfErrno(err, ErrnoContext::kOpen), "open", err);
  }
  fd_ = fd;

  v4l2_capability cap{};
  if (xioctl(VIDIOC_QUERYCAP, &cap) == -1) {
    const int err = errno;
    const Status s = fail(statusOfErrno(err, ErrnoContext::kOpen), "VIDIOC_QUERYCAP", err);
    v4l2_close(fd_);
    fd_ = -1;
    return s;
  }
  // device_caps describes this node; capabilities the whole physical device.
  const std::uint32_t caps =
      (cap.capabilities & V4L2_CAP_DEVICE_CAPS) != 0 ? cap.device_caps : cap.capabilities;
  if ((caps & V4L2_CAP_VIDEO_CAPTURE) == 0 || (caps & V4L2_CAP_STREAMING) == 0) {
    const Status s = failText(Status::kUnsupportedFormat, "VIDIOC_QUERYCAP",
                              "not a video capture node with streaming I/O");
    v4l2_close(fd_);
    fd_ = -1;
    return s;
  }

  streaming_ = false;
  grey_source_ = GreySource::kNone;
  camera_fourcc_ = 0;
  bad_frames_ = 0;
  dropped_frames_ = 0;
  return Status::kOk;
}

// ---------------------------------------------------------------- configure

Status V4l2Camera::doConfigure(const CameraRequest& request, CameraFormat* granted) {
  // CameraPort has refused null, negative and non-finite requests.
  if ((request.width == 0) != (request.height == 0))
    return failText(Status::kInvalidArgument, "configure", "bad request (only one of width/height)");

  // A failed configure leaves the port open but unconfigured (CameraPort):
  // the device may already hold a new format.
  Status s = chooseGreySource();
  if (s == Status::kOk) s = setFormat(request.width, request.height);
  if (s == Status::kOk) s = setFrameRate(request.fps);
  if (s != Status::kOk) {
    grey_source_ = GreySource::kNone;
    return s;
  }
  if (grey_source_ == GreySource::kYuyv) grey_copy_.resize(std::size_t(width_) * std::size_t(height_));
  granted->width = width_;
  granted->height = height_;
  granted->fps = fps_;
  return Status::kOk;
}

Status V4l2Camera::chooseGreySource() {
  // Through libv4l2 the list holds the camera's own formats and, flagged
  // V4L2_FMT_FLAG_EMULATED, those libv4lconvert makes from them. GREY is
  // never emulated (libv4lconvert does not produce it), so a camera's own
  // GREY is taken as is, then its own YUYV (Y copied out), and otherwise
  // whatever libv4lconvert turns into YUV 4:2:0, whose Y plane is grey.
  bool grey = false;
  bool yuyv = false;
  bool yuv420 = false;
  std::uint32_t first = 0;
  std::uint32_t index = 0;
  for (; index < kMaxFormatsEnumerated; ++index) {
    v4l2_fmtdesc desc{};
    desc.index = index;
    desc.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (xioctl(VIDIOC_ENUM_FMT, &desc) == -1) {
      const int err = errno;
      if (err == EINVAL) break;  // the end of the list
      return fail(statusOfErrno(err, ErrnoContext::kDevice), "VIDIOC_ENUM_FMT", err);
    }
    const bool emulated = (desc.flags & V4L2_FMT_FLAG_EMULATED) != 0;
    if (index == 0) first = desc.pixelformat;
    if (desc.pixelformat == V4L2_PIX_FMT_GREY && !emulated) grey = true;
    if (desc.pixelformat == V4L2_PIX_FMT_YUYV && !emulated) yuyv = true;
    if (desc.pixelformat == V4L2_PIX_FMT_YUV420) yuv420 = true;
  }
  if (grey) {
    grey_source_ = GreySource::kGrey;
    camera_fourcc_ = V4L2_PIX_FMT_GREY;
  } else if (yuyv) {
    grey_source_ = GreySource::kYuyv;
    camera_fourcc_ = V4L2_PIX_FMT_YUYV;
  } else if (yuv420) {
    grey_source_ = GreySource::kYuv420;
    camera_fourcc_ = 0;  // the camera's own format is known after S_FMT
  } else {
    char text[128];
    char name[5];
    fourccText(first, name);
    std::snprintf(text, sizeof text,
                  "no format becomes grey (%u listed, first '%s'; need GREY, YUYV or one "
                  "libv4lconvert converts)",
                  unsigned(index), index > 0 ? name : "none");
    return failText(Status::kUnsupportedFormat, "VIDIOC_ENUM_FMT", text);
  }
  return Status::kOk;
}

Status V4l2Camera::setFormat(int width, int height) {
  v4l2_format fmt{};
  fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (width == 0) {
    // Keep the camera's current size.
    if (xioctl(VIDIOC_G_FMT, &fmt) == -1) {
      const int err = errno;
      return fail(statusOfErrno(err, ErrnoContext::kDevice), "VIDIOC_G_FMT", err);
    }
    width = int(fmt.fmt.pix.width);
    height = int(fmt.fmt.pix.height);
    fmt = v4l2_format{};
    fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  }
  const std::uint32_t wanted =
      grey_source_ == GreySource::kGrey ? V4L2_PIX_FMT_GREY
      : grey_source_ == GreySource::kYuyv ? V4L2_PIX_FMT_YUYV
                                          : V4L2_PIX_FMT_YUV420;
  fmt.fmt.pix.width = std::uint32_t(width);
  fmt.fmt.pix.height = std::uint32_t(height);
  fmt.fmt.pix.pixelformat = wanted;
  fmt.fmt.pix.field = V4L2_FIELD_ANY;
  // The driver answers with its nearest size (V4L2: S_FMT adjusts, it does
  // not refuse a size); the caller reads what was granted.
  if (xioctl(VIDIOC_S_FMT, &fmt) == -1) {
    const int err = errno;
    return fail(statusOfErrno(err, ErrnoContext::kDevice), "VIDIOC_S_FMT", err);
  }
  if (fmt.fmt.pix.pixelformat != wanted) {
    char text[128];
    char asked[5];
    char got[5];
    fourccText(wanted, asked);
    fourccText(fmt.fmt.pix.pixelformat, got);
    if (grey_source_ == GreySource::kYuv420)
      std::snprintf(text, sizeof text, "asked libv4lconvert for '%s', the camera gives '%s', which it cannot convert",
                    asked, got);
    else
      std::snprintf(text, sizeof text, "asked for '%s', the driver set '%s'", asked, got);
    return failText(Status::kUnsupportedFormat, "VIDIOC_S_FMT", text);
  }
  const int w = int(fmt.fmt.pix.width);
  const int h = int(fmt.fmt.pix.height);
  if (w <= 0 || h <= 0) return failText(Status::kUnsupportedFormat, "VIDIOC_S_FMT", "the driver set an empty size");
  const int bpp = lumaBytesPerPixel(wanted);
  int bpl = int(fmt.fmt.pix.bytesperline);
  if (bpl == 0) bpl = w * bpp;  // some drivers leave it 0 for packed formats
  if (bpl < w * bpp)
    return failText(Status::kUnsupportedFormat, "VIDIOC_S_FMT", "bytesperline below one row of pixels");
  width_ = w;
  height_ = h;
  bytes_per_line_ = bpl;
  min_bytes_ = greyBytesNeeded(wanted, bpl, w, h);
  // libv4l2 answers with the destination format only; for the YUV 4:2:0
  // route the camera's own format stays hidden behind libv4lconvert.
  if (grey_source_ == GreySource::kYuv420) camera_fourcc_ = wanted;
  return Status::kOk;
}

Status V4l2Camera::setFrameRate(double fps) {
  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(VIDIOC_G_PARM, &parm) == -1) {
    const int err = errno;
    // A driver without frame-rate control: the rate is whatever it delivers.
    if (err == EINVAL || err == ENOTTY) {
      fps_ = 0.0;
      return Status::kOk;
    }
    return fail(statusOfErrno(err, ErrnoContext::kDevice), "VIDIOC_G_PARM", err);
  }
  if (fps > 0.0 && (parm.parm.capture.capability & V4L2_CAP_TIMEPERFRAME) != 0) {
    // timeperframe is seconds per frame as a fraction: 1000 / (1000 fps)
    // keeps three decimals of a fractional rate such as 29.97.
    parm.parm.capture.timeperframe.numerator = 1000;
    parm.parm.capture.timeperframe.denominator = std::uint32_t(std::lround(fps * 1000.0));
    if (xioctl(VIDIOC_S_PARM, &parm) == -1) {
      const int err = errno;
      if (err != EINVAL && err != ENOTTY)
        return fail(statusOfErrno(err, ErrnoContext::kDevice), "VIDIOC_S_PARM", err);
      // Refused: keep the current rate and report it.
      parm = v4l2_streamparm{};
      parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      if (xioctl(VIDIOC_G_PARM, &parm) == -1) {
        const int err2 = errno;
        return fail(statusOfErrno(err2, ErrnoContext::kDevice), "VIDIOC_G_PARM", err2);
      }
    }
  }
  const v4l2_fract tpf = parm.parm.capture.timeperframe;
  fps_ = (tpf.numerator != 0 && tpf.denominator != 0) ? double(tpf.denominator) / double(tpf.numerator) : 0.0;
  return Status::kOk;
}

// ---------------------------------------------------------------- start / stop

Status V4l2Camera::doStart() {
  v4l2_requestbuffers req{};
  req.count = std::uint32_t(options_.buffer_count);
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (xioctl(VIDIOC_REQBUFS, &req) == -1) {
    const int err = errno;
    return fail(statusOfErrno(err, ErrnoContext::kDevice), "VIDIOC_REQBUFS", err);
  }
  if (req.count < 2) {
    freeBuffers();
    return failText(Status::kUnsupportedFormat, "VIDIOC_REQBUFS", "the driver granted fewer than 2 buffers");
  }
  // A driver may grant more than asked; the extra ones stay with it, unqueued.
  buffer_count_ = req.count < std::uint32_t(kMaxBuffers) ? int(req.count) : kMaxBuffers;

  // After kDeviceLost the buffers stay for close() (doClose) to free.
  const Status s = mapAndQueueBuffers();
  if (s != Status::kOk) {
    if (s != Status::kDeviceLost) {
      unmapBuffers();
      freeBuffers();
    }
    return s;
  }
  v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(VIDIOC_STREAMON, &type) == -1) {
    const int err = errno;
    const Status st = fail(statusOfErrno(err, ErrnoContext::kDevice), "VIDIOC_STREAMON", err);
    if (st != Status::kDeviceLost) {
      unmapBuffers();
      freeBuffers();
    }
    return st;
  }
  streaming_ = true;
  have_sequence_ = false;
  last_timestamp_ns_ = 0;
  dropped_frames_ = 0;
  return Status::kOk;
}

Status V4l2Camera::mapAndQueueBuffers() {
  for (int i = 0; i < buffer_count_; ++i) {
    v4l2_buffer buf{};
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    buf.index = std::uint32_t(i);
    if (xioctl(VIDIOC_QUERYBUF, &buf) == -1) {
      const int err = errno;
      return fail(statusOfErrno(err, ErrnoContext::kDevice), "VIDIOC_QUERYBUF", err);
    }
    if (buf.length < min_bytes_)
      return failText(Status::kUnsupportedFormat, "VIDIOC_QUERYBUF", "a buffer is smaller than one frame");
    void* p = v4l2_mmap(nullptr, buf.length, PROT_READ, MAP_SHARED, fd_, buf.m.offset);
    if (p == MAP_FAILED) {
      const int err = errno;
      return fail(Status::kDeviceLost, "mmap", err);
    }
    buffers_[i].start = p;
    buffers_[i].length = buf.length;
  }
  for (int i = 0; i < buffer_count_; ++i) {
    v4l2_buffer buf{};
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    buf.index = std::uint32_t(i);
    if (xioctl(VIDIOC_QBUF, &buf) == -1) {
      const int err = errno;
      return fail(statusOfErrno(err, ErrnoContext::kDevice), "VIDIOC_QBUF", err);
    }
  }
  return Status::kOk;
}

void V4l2Camera::unmapBuffers() {
  for (MappedBuffer& b : buffers_) {
    if (b.start != nullptr) v4l2_munmap(b.start, b.length);
    b = MappedBuffer{};
  }
}

void V4l2Camera::freeBuffers() {
  // REQBUFS with count 0 gives the buffers back to the driver (after they
  // are unmapped); errors are of no use here, the caller is cleaning up.
  v4l2_requestbuffers req{};
  req.count = 0;
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  (void)xioctl(VIDIOC_REQBUFS, &req);
  buffer_count_ = 0;
}

Status V4l2Camera::doStop() {
  v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(VIDIOC_STREAMOFF, &type) == -1) {
    const int err = errno;
    return lose("VIDIOC_STREAMOFF", err);
  }
  streaming_ = false;  // STREAMOFF takes back every buffer, held or queued
  unmapBuffers();
  freeBuffers();
  return Status::kOk;
}

// Called from any state: after kDeviceLost, CameraPort skips stop and
// release, so this frees whatever the lost device left behind.
void V4l2Camera::doClose() {
  if (fd_ >= 0) {
    if (streaming_) {
      v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      (void)xioctl(VIDIOC_STREAMOFF, &type);
    }
    if (buffer_count_ > 0) {
      unmapBuffers();
      freeBuffers();
    }
    v4l2_close(fd_);
  }
  fd_ = -1;
  streaming_ = false;
  buffer_count_ = 0;
  grey_source_ = GreySource::kNone;
}

// ---------------------------------------------------------------- frames

Status V4l2Camera::doAcquire(int timeout_ms, Frame* frame) {

  // poll first, DQBUF when it says a buffer is done: libv4l2 prints a line
  // on stderr for every failed DQBUF, EAGAIN included, so the port does not
  // probe with DQBUF. EAGAIN after POLLIN (a spurious wake-up, or a storm of
  // them) and EINTR just wait again, for the time left, never longer.
  const std::int64_t deadline_ns = monotonicNowNs() + std::int64_t(timeout_ms) * 1000000;
  v4l2_buffer buf{};
  for (;;) {
    const std::int64_t left_ns = deadline_ns - monotonicNowNs();
    const int left_ms = left_ns > 0 ? int((left_ns + 999999) / 1000000) : 0;
    pollfd p{};
    p.fd = fd_;
    p.events = POLLIN;
    const int r = ::poll(&p, 1, left_ms);
    if (r == -1) {
      const int err = errno;
      if (err == EINTR) continue;  // a signal: wait again for the time left
      return lose("poll", err);
    }
    if (r == 0) return Status::kTimeout;
    if ((p.revents & POLLNVAL) != 0) return lose("poll", EBADF);
    // POLLIN, or POLLERR/POLLHUP: DQBUF says which (ENODEV, EIO, …).
    buf = v4l2_buffer{};
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    if (v4l2_ioctl(fd_, VIDIOC_DQBUF, &buf) == 0) break;
    const int err = errno;
    if (err == EINTR) continue;
    if (err != EAGAIN) return lose("VIDIOC_DQBUF", err);
    if ((p.revents & POLLIN) == 0)
      return failText(Status::kDeviceLost, "poll", "the device reported an error or hang-up and has no frame");
    if (left_ms == 0) return Status::kTimeout;
  }

  if (buf.index >= std::uint32_t(buffer_count_)) {
    char text[96];
    std::snprintf(text, sizeof text, "the driver returned buffer %u of %d", unsigned(buf.index), buffer_count_);
    return failText(Status::kDeviceLost, "VIDIOC_DQBUF", text);
  }
  held_index_ = buf.index;

  const bool flagged = (buf.flags & V4L2_BUF_FLAG_ERROR) != 0;
  if (flagged || buf.bytesused < min_bytes_) {
    // A corrupt frame is skipped: its buffer goes straight back.
    ++bad_frames_;
    char text[112];
    if (flagged)
      std::snprintf(text, sizeof text, "frame %u flagged V4L2_BUF_FLAG_ERROR; skipped", unsigned(buf.sequence));
    else
      std::snprintf(text, sizeof text, "short frame %u: bytesused %u of %u; skipped", unsigned(buf.sequence),
                    unsigned(buf.bytesused), unsigned(min_bytes_));
    v4l2_buffer q{};
    q.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    q.memory = V4L2_MEMORY_MMAP;
    q.index = buf.index;
    if (xioctl(VIDIOC_QBUF, &q) == -1) {
      const int err = errno;
      return lose("VIDIOC_QBUF", err);
    }
    return failText(Status::kBadData, "VIDIOC_DQBUF", text);
  }

  // Frames the driver dropped show as gaps in its sequence counter (unsigned
  // subtraction wraps correctly at 2^32).
  if (have_sequence_) dropped_frames_ += buf.sequence - last_sequence_ - 1u;
  have_sequence_ = true;
  last_sequence_ = buf.sequence;

  std::int64_t stamp_ns = 0;
  const bool monotonic =
      (buf.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
  if (monotonic && (buf.timestamp.tv_sec != 0 || buf.timestamp.tv_usec != 0))
    stamp_ns = std::int64_t(buf.timestamp.tv_sec) * 1000000000 + std::int64_t(buf.timestamp.tv_usec) * 1000;
  else
    stamp_ns = monotonicNowNs();
  // The engine needs strictly increasing time (a zero dt would stall the
  // motion model); equal stamps come from coarse driver clocks.
  if (stamp_ns <= last_timestamp_ns_) stamp_ns = last_timestamp_ns_ + 1;
  last_timestamp_ns_ = stamp_ns;

  frame->timestamp_ns = stamp_ns;
  frame->sequence = buf.sequence;
  const auto* pixels = static_cast<const std::uint8_t*>(buffers_[buf.index].start);
  if (grey_source_ == GreySource::kYuyv) {
    copyYuyvLuma(pixels, bytes_per_line_, width_, height_, grey_copy_.data());
    frame->image = GreyImageView{grey_copy_.data(), width_, height_, width_};
  } else {
    // GREY, or the Y plane that starts a YUV 4:2:0 frame.
    frame->image = GreyImageView{pixels, width_, height_, bytes_per_line_};
  }
  return Status::kOk;
}

Status V4l2Camera::doRelease() {
  v4l2_buffer q{};
  q.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  q.memory = V4L2_MEMORY_MMAP;
  q.index = held_index_;
  if (xioctl(VIDIOC_QBUF, &q) == -1) {
    const int err = errno;
    return lose("VIDIOC_QBUF", err);
  }
  return Status::kOk;
}

}  // namespace didslam::v4l2
