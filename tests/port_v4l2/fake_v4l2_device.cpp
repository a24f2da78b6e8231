// The fake V4L2 device: a syscall() that answers the fake's path and fd, and
// the driver model behind it (formats, buffers, streaming, faults).
//
// Only libc calls that do not go through syscall() are used inside (open of
// memfd_create/eventfd, pwrite, ftruncate, mmap, read, write, close): 32-bit
// ARM pads 64-bit syscall arguments, and libc does that right.
#include "fake_v4l2_device.hpp"

#include <dlfcn.h>
#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/eventfd.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

namespace didslam::test {

namespace {

constexpr int kMaxFakeBuffers = 32;
constexpr long kPage = 4096;

struct BufferState {
  bool queued = false;  // owned by the driver, waiting to be filled
  bool done = false;    // filled, waiting to be dequeued
  std::uint32_t bytesused = 0;
  std::uint32_t flags = 0;
  std::uint32_t sequence = 0;
  timeval timestamp{};
  // Where the application (or libv4l2) mapped it: the kernel reports
  // V4L2_BUF_FLAG_MAPPED while any mapping lasts, and libv4l2 relies on it.
  void* mappings[4] = {};
};

struct Fault {
  int err = 0;
  int count = 0;
};

struct Device {
  std::mutex mutex;
  FakeCameraSpec spec;
  bool present = true;
  bool busy_open = false;
  bool busy_streaming = false;

  // The open handle (one at a time: a second open answers EBUSY).
  int fd = -1;  // an eventfd: one count per done buffer
  int memfd = -1;
  v4l2_pix_format pix{};
  int fps = 0;
  int buffer_count = 0;
  std::uint32_t buffer_length = 0;
  BufferState buffers[kMaxFakeBuffers];
  // Buffers in the order they were queued, and in the order they were filled.
  int queue_order[kMaxFakeBuffers] = {};
  int queue_head = 0;
  int queue_size = 0;
  int done_order[kMaxFakeBuffers] = {};
  int done_head = 0;
  int done_size = 0;
  bool streaming = false;
  std::uint32_t sequence = 0;

  int frames_pending = 0;
  Fault faults[8];
  int fault_head = 0;
  int fault_size = 0;
  bool short_next = false;
  std::uint32_t short_bytes = 0;
  bool error_next = false;
  FakeStats stats;
};

Device& device() {
  static Device d;
  return d;
}

long failWith(int err) {
  errno = err;
  return -1;
}

const FakeFormat* findFormat(const FakeCameraSpec& spec, std::uint32_t fourcc) {
  for (int i = 0; i < spec.format_count; ++i)
    if (spec.formats[i].fourcc == fourcc) return &spec.formats[i];
  return nullptr;
}

// The size and layout a driver would choose for a format request.
void adjustFormat(const Device& d, v4l2_pix_format* pix) {
  const FakeFormat* f = findFormat(d.spec, pix->pixelformat);
  if (f == nullptr) f = &d.spec.formats[0];  // drivers replace an unknown format by one of theirs
  int best = 0;
  long best_distance = -1;
  for (int i = 0; i < f->size_count; ++i) {
    const long dw = long(f->sizes[i][0]) - long(pix->width);
    const long dh = long(f->sizes[i][1]) - long(pix->height);
    const long distance = (dw < 0 ? -dw : dw) + (dh < 0 ? -dh : dh);
    if (best_distance < 0 || distance < best_distance) {
      best = i;
      best_distance = distance;
    }
  }
  const std::uint32_t w = std::uint32_t(f->sizes[best][0]);
  const std::uint32_t h = std::uint32_t(f->sizes[best][1]);
  *pix = v4l2_pix_format{};
  pix->width = w;
  pix->height = h;
  pix->pixelformat = f->fourcc;
  pix->field = V4L2_FIELD_NONE;
  pix->colorspace = V4L2_COLORSPACE_SRGB;
  switch (f->fourcc) {
    case V4L2_PIX_FMT_GREY:
      pix->bytesperline = w + std::uint32_t(d.spec.grey_row_padding);
      pix->sizeimage = pix->bytesperline * h;
      break;
    case V4L2_PIX_FMT_YUYV:
    case V4L2_PIX_FMT_UYVY:
      pix->bytesperline = 2 * w;
      pix->sizeimage = pix->bytesperline * h;
      break;
    default:  // compressed: a fixed budget per frame
      pix->bytesperline = 0;
      pix->sizeimage = w * h;
      break;
  }
}

// Writes the frame of d.sequence into buffer i, as the camera's format lays it out.
void fillBuffer(Device& d, int i) {
  // A row at a time through pwrite: no allocation, no mapping of our own.
  unsigned char row[2 * 2048 + 256];
  const int w = int(d.pix.width);
  const int h = int(d.pix.height);
  const std::uint32_t seq = d.sequence;
  const off_t base = off_t(i) * off_t(d.buffer_length);
  for (int y = 0; y < h; ++y) {
    std::size_t n = 0;
    switch (d.pix.pixelformat) {
      case V4L2_PIX_FMT_GREY:
        for (int x = 0; x < w; ++x) row[x] = fakePixel(seq, x, y);
        // Padding bytes a port must skip.
        for (int x = w; x < int(d.pix.bytesperline); ++x) row[x] = 0xEE;
        n = d.pix.bytesperline;
        break;
      case V4L2_PIX_FMT_YUYV:
        for (int x = 0; x < w; ++x) {
          row[2 * x] = fakePixel(seq, x, y);
          row[2 * x + 1] = std::uint8_t(x & 1 ? 200 : 60);  // V, U: chroma a port must not take for Y
        }
        n = d.pix.bytesperline;
        break;
      case V4L2_PIX_FMT_UYVY:
        for (int x = 0; x < w; ++x) {
          row[2 * x] = std::uint8_t(x & 1 ? 200 : 60);
          row[2 * x + 1] = fakePixel(seq, x, y);
        }
        n = d.pix.bytesperline;
        break;
      default:
        for (int x = 0; x < w; ++x) row[x] = std::uint8_t(x);
        n = std::size_t(w);
        break;
    }
    const off_t offset = base + off_t(y) * off_t(n);
    if (pwrite(d.memfd, row, n, offset) != ssize_t(n)) std::abort();  // the fake itself broke
  }
}

void signalDone(Device& d) {
  const std::uint64_t one = 1;
  if (write(d.fd, &one, sizeof one) != ssize_t(sizeof one)) std::abort();
}

// Moves frames into queued buffers while the camera has frames to give.
void produce(Device& d) {
  while (d.streaming && d.present && d.frames_pending > 0 && d.queue_size > 0) {
    const int i = d.queue_order[d.queue_head];
    d.queue_head = (d.queue_head + 1) % kMaxFakeBuffers;
    --d.queue_size;
    --d.frames_pending;
    fillBuffer(d, i);
    BufferState& b = d.buffers[i];
    b.queued = false;
    b.done = true;
    b.sequence = d.sequence++;
    b.bytesused = d.pix.sizeimage;
    b.flags = 0;
    if (d.short_next) {
      b.bytesused = d.short_bytes;
      d.short_next = false;
    }
    if (d.error_next) {
      b.flags |= V4L2_BUF_FLAG_ERROR;
      d.error_next = false;
    }
    b.timestamp = timeval{};
    if (d.spec.driver_timestamps) {
      timespec t{};
      clock_gettime(CLOCK_MONOTONIC, &t);
      b.timestamp.tv_sec = t.tv_sec;
      b.timestamp.tv_usec = suseconds_t(t.tv_nsec / 1000);
    }
    d.done_order[(d.done_head + d.done_size) % kMaxFakeBuffers] = i;
    ++d.done_size;
    ++d.stats.frames_produced;
    signalDone(d);
  }
}

void drainEvents(Device& d) {
  std::uint64_t v = 0;
  while (read(d.fd, &v, sizeof v) == ssize_t(sizeof v)) {
  }
}

void streamOff(Device& d) {
  d.streaming = false;
  for (int i = 0; i < d.buffer_count; ++i) {
    BufferState& b = d.buffers[i];
    b.queued = b.done = false;
    b.bytesused = 0;
    b.flags = 0;
  }
  d.queue_head = d.queue_size = 0;
  d.done_head = d.done_size = 0;
  if (d.fd >= 0) drainEvents(d);
}

void freeBuffers(Device& d) {
  if (d.memfd >= 0) ::close(d.memfd);
  d.memfd = -1;
  for (BufferState& b : d.buffers) b = BufferState{};
  d.buffer_count = 0;
  d.buffer_length = 0;
}

void fillBufferInfo(const Device& d, int i, v4l2_buffer* buf) {
  const BufferState& b = d.buffers[i];
  buf->index = std::uint32_t(i);
  buf->type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  buf->memory = V4L2_MEMORY_MMAP;
  buf->length = d.buffer_length;
  buf->m.offset = std::uint32_t(i) * d.buffer_length;
  buf->bytesused = b.bytesused;
  buf->sequence = b.sequence;
  buf->timestamp = b.timestamp;
  buf->field = V4L2_FIELD_NONE;
  buf->flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC | V4L2_BUF_FLAG_TSTAMP_SRC_EOF;
  for (void* m : b.mappings)
    if (m != nullptr) buf->flags |= V4L2_BUF_FLAG_MAPPED;
  if (b.queued) buf->flags |= V4L2_BUF_FLAG_QUEUED;
  if (b.done) buf->flags |= V4L2_BUF_FLAG_DONE;
  buf->flags |= b.flags;
}

long fakeIoctl(Device& d, unsigned int request, void* arg) {
  if (!d.present) return failWith(ENODEV);
  switch (request) {
    case VIDIOC_QUERYCAP: {
      auto* cap = static_cast<v4l2_capability*>(arg);
      *cap = v4l2_capability{};
      std::snprintf(reinterpret_cast<char*>(cap->driver), sizeof cap->driver, "didslam-fake");
      std::snprintf(reinterpret_cast<char*>(cap->card), sizeof cap->card, "didslam fake camera");
      std::snprintf(reinterpret_cast<char*>(cap->bus_info), sizeof cap->bus_info, "platform:didslam-fake");
      cap->version = 0x00051000;
      cap->device_caps = d.spec.capabilities;
      cap->capabilities = d.spec.capabilities | V4L2_CAP_DEVICE_CAPS;
      return 0;
    }
    case VIDIOC_ENUM_FMT: {
      auto* desc = static_cast<v4l2_fmtdesc*>(arg);
      if (desc->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || desc->index >= std::uint32_t(d.spec.format_count))
        return failWith(EINVAL);
      const std::uint32_t index = desc->index;
      const std::uint32_t type = desc->type;
      *desc = v4l2_fmtdesc{};
      desc->index = index;
      desc->type = type;
      desc->pixelformat = d.spec.formats[index].fourcc;
      if (desc->pixelformat == V4L2_PIX_FMT_H264) desc->flags = V4L2_FMT_FLAG_COMPRESSED;
      std::snprintf(reinterpret_cast<char*>(desc->description), sizeof desc->description, "fake %u", unsigned(index));
      return 0;
    }
    case VIDIOC_ENUM_FRAMESIZES: {
      auto* fs = static_cast<v4l2_frmsizeenum*>(arg);
      const FakeFormat* f = findFormat(d.spec, fs->pixel_format);
      if (f == nullptr || fs->index >= std::uint32_t(f->size_count)) return failWith(EINVAL);
      fs->type = V4L2_FRMSIZE_TYPE_DISCRETE;
      fs->discrete.width = std::uint32_t(f->sizes[fs->index][0]);
      fs->discrete.height = std::uint32_t(f->sizes[fs->index][1]);
      return 0;
    }
    case VIDIOC_ENUM_FRAMEINTERVALS: {
      auto* fi = static_cast<v4l2_frmivalenum*>(arg);
      if (findFormat(d.spec, fi->pixel_format) == nullptr || fi->index >= std::uint32_t(d.spec.fps_count))
        return failWith(EINVAL);
      fi->type = V4L2_FRMIVAL_TYPE_DISCRETE;
      fi->discrete.numerator = 1;
      fi->discrete.denominator = std::uint32_t(d.spec.fps_choices[fi->index]);
      return 0;
    }
    case VIDIOC_G_FMT: {
      auto* fmt = static_cast<v4l2_format*>(arg);
      if (fmt->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return failWith(EINVAL);
      fmt->fmt.pix = d.pix;
      return 0;
    }
    case VIDIOC_TRY_FMT:
    case VIDIOC_S_FMT: {
      auto* fmt = static_cast<v4l2_format*>(arg);
      if (fmt->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return failWith(EINVAL);
      if (request == VIDIOC_S_FMT && (d.busy_streaming || d.buffer_count > 0)) return failWith(EBUSY);
      adjustFormat(d, &fmt->fmt.pix);
      if (request == VIDIOC_S_FMT) d.pix = fmt->fmt.pix;
      return 0;
    }
    case VIDIOC_G_PARM:
    case VIDIOC_S_PARM: {
      auto* parm = static_cast<v4l2_streamparm*>(arg);
      if (parm->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || d.spec.fps_count == 0) return failWith(EINVAL);
      if (request == VIDIOC_S_PARM) {
        const v4l2_fract t = parm->parm.capture.timeperframe;
        const double wanted = t.numerator != 0 ? double(t.denominator) / double(t.numerator) : 0.0;
        int best = d.spec.fps_choices[0];
        for (int i = 1; i < d.spec.fps_count; ++i) {
          const double a = d.spec.fps_choices[i] - wanted;
          const double b = best - wanted;
          if ((a < 0 ? -a : a) < (b < 0 ? -b : b)) best = d.spec.fps_choices[i];
        }
        if (wanted > 0.0) d.fps = best;
      }
      parm->parm.capture = v4l2_captureparm{};
      parm->parm.capture.capability = V4L2_CAP_TIMEPERFRAME;
      parm->parm.capture.timeperframe.numerator = 1;
      parm->parm.capture.timeperframe.denominator = std::uint32_t(d.fps);
      return 0;
    }
    case VIDIOC_REQBUFS: {
      auto* req = static_cast<v4l2_requestbuffers*>(arg);
      if (req->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || req->memory != V4L2_MEMORY_MMAP) return failWith(EINVAL);
      if (d.busy_streaming || d.streaming) return failWith(EBUSY);
      for (int i = 0; i < d.buffer_count; ++i)
        for (void* m : d.buffers[i].mappings)
          if (m != nullptr) return failWith(EBUSY);  // as vb2: buffers still mapped
      freeBuffers(d);
      streamOff(d);
      if (req->count == 0) {
        d.stats.buffers_requested = 0;
        return 0;
      }
      int count = int(req->count);
      if (count > d.spec.max_buffers) count = d.spec.max_buffers;
      if (count > kMaxFakeBuffers) count = kMaxFakeBuffers;
      d.buffer_length = std::uint32_t((long(d.pix.sizeimage) + kPage - 1) / kPage * kPage);
      d.memfd = memfd_create("didslam-fake-v4l2", MFD_CLOEXEC);
      if (d.memfd < 0 || ftruncate(d.memfd, off_t(count) * off_t(d.buffer_length)) != 0) std::abort();
      d.buffer_count = count;
      for (int i = 0; i < count; ++i) d.buffers[i] = BufferState{};
      req->count = std::uint32_t(count);
      d.stats.buffers_requested = count;
      return 0;
    }
    case VIDIOC_QUERYBUF: {
      auto* buf = static_cast<v4l2_buffer*>(arg);
      if (buf->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || buf->index >= std::uint32_t(d.buffer_count))
        return failWith(EINVAL);
      fillBufferInfo(d, int(buf->index), buf);
      return 0;
    }
    case VIDIOC_QBUF: {
      auto* buf = static_cast<v4l2_buffer*>(arg);
      if (buf->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || buf->memory != V4L2_MEMORY_MMAP ||
          buf->index >= std::uint32_t(d.buffer_count))
        return failWith(EINVAL);
      BufferState& b = d.buffers[buf->index];
      if (b.queued || b.done) return failWith(EINVAL);  // the kernel refuses a buffer it already owns
      b.queued = true;
      d.queue_order[(d.queue_head + d.queue_size) % kMaxFakeBuffers] = int(buf->index);
      ++d.queue_size;
      fillBufferInfo(d, int(buf->index), buf);
      produce(d);
      return 0;
    }
    case VIDIOC_DQBUF: {
      auto* buf = static_cast<v4l2_buffer*>(arg);
      ++d.stats.dqbuf_calls;
      if (buf->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return failWith(EINVAL);
      if (d.fault_size > 0) {
        Fault& f = d.faults[d.fault_head];
        const int err = f.err;
        if (--f.count == 0) {
          d.fault_head = (d.fault_head + 1) % 8;
          --d.fault_size;
        }
        if (err == EAGAIN) ++d.stats.eagain_returned;
        return failWith(err);
      }
      if (!d.streaming) return failWith(EINVAL);
      if (d.done_size == 0) {
        ++d.stats.eagain_returned;
        return failWith(EAGAIN);
      }
      const int i = d.done_order[d.done_head];
      d.done_head = (d.done_head + 1) % kMaxFakeBuffers;
      --d.done_size;
      std::uint64_t v = 0;
      if (read(d.fd, &v, sizeof v) != ssize_t(sizeof v)) std::abort();  // one count per done buffer
      fillBufferInfo(d, i, buf);
      d.buffers[i].done = false;
      buf->flags &= ~std::uint32_t(V4L2_BUF_FLAG_DONE);
      return 0;
    }
    case VIDIOC_STREAMON:
      if (d.buffer_count == 0) return failWith(EINVAL);
      d.streaming = true;
      d.sequence = 0;  // drivers count the frames of each stream from 0
      produce(d);
      return 0;
    case VIDIOC_STREAMOFF:
      streamOff(d);
      return 0;
    default:
      // Controls, inputs, standards, …: this camera has none.
      return failWith(request == VIDIOC_QUERYCTRL || request == VIDIOC_G_CTRL || request == VIDIOC_S_CTRL ||
                              request == VIDIOC_QUERY_EXT_CTRL || request == VIDIOC_ENUMINPUT
                          ? EINVAL
                          : ENOTTY);
  }
}

long fakeOpen(Device& d, const char* path) {
  if (!d.present) return failWith(ENOENT);
  if (d.busy_open || d.fd >= 0) return failWith(EBUSY);
  const int fd = eventfd(0, EFD_NONBLOCK | EFD_SEMAPHORE | EFD_CLOEXEC);
  if (fd < 0) return -1;
  (void)path;
  d.fd = fd;
  d.streaming = false;
  d.buffer_count = 0;
  d.sequence = 0;
  d.fault_size = 0;
  d.fault_head = 0;
  if (d.pix.width == 0) {
    // Power-on format: the first format at its first size.
    v4l2_pix_format pix{};
    pix.pixelformat = d.spec.formats[0].fourcc;
    pix.width = std::uint32_t(d.spec.formats[0].sizes[0][0]);
    pix.height = std::uint32_t(d.spec.formats[0].sizes[0][1]);
    adjustFormat(d, &pix);
    d.pix = pix;
  }
  ++d.stats.opens;
  return fd;
}

long fakeClose(Device& d) {
  streamOff(d);
  freeBuffers(d);
  ::close(d.fd);
  d.fd = -1;
  return 0;
}

long fakeMmap(Device& d, void* addr, std::size_t length, int prot, int flags, long long offset) {
  if (!d.present) return failWith(ENODEV);
  if (offset < 0 || offset % d.buffer_length != 0 || offset / d.buffer_length >= d.buffer_count ||
      length > d.buffer_length)
    return failWith(EINVAL);
  void* p = ::mmap(addr, length, prot, flags, d.memfd, off_t(offset));
  if (p == MAP_FAILED) return -1;
  BufferState& b = d.buffers[offset / d.buffer_length];
  for (void*& m : b.mappings)
    if (m == nullptr) {
      m = p;
      break;
    }
  return reinterpret_cast<long>(p);
}

// Forgets a mapping of a fake buffer (the unmapping itself is the kernel's).
void forgetMapping(Device& d, void* addr) {
  for (int i = 0; i < kMaxFakeBuffers; ++i)
    for (void*& m : d.buffers[i].mappings)
      if (m == addr) m = nullptr;
}

bool isFakePath(const Device& d, const char* path) {
  return path != nullptr && std::strcmp(path, d.spec.path) == 0;
}

using SyscallFn = long (*)(long, ...);

SyscallFn realSyscall() {
  static SyscallFn fn = reinterpret_cast<SyscallFn>(dlsym(RTLD_NEXT, "syscall"));
  return fn;
}

}  // namespace

std::uint8_t fakePixel(std::uint32_t sequence, int x, int y) {
  return std::uint8_t((std::uint32_t(x) * 3u + std::uint32_t(y) * 7u + sequence * 11u) & 0xffu);
}

void FakeV4l2Device::reset(const FakeCameraSpec& spec) {
  Device& d = device();
  std::lock_guard<std::mutex> lock(d.mutex);
  if (d.fd >= 0) fakeClose(d);
  d.spec = spec;
  d.present = true;
  d.busy_open = false;
  d.busy_streaming = false;
  d.pix = v4l2_pix_format{};
  d.fps = spec.fps_count > 0 ? spec.fps_choices[0] : 0;
  d.frames_pending = 0;
  d.fault_size = 0;
  d.fault_head = 0;
  d.short_next = false;
  d.error_next = false;
  d.sequence = 0;
  d.stats = FakeStats{};
}

FakeCameraSpec FakeV4l2Device::defaultSpec() {
  FakeCameraSpec s;
  s.formats[0] = FakeFormat{V4L2_PIX_FMT_YUYV, {{640, 480}, {320, 240}}, 2};
  s.formats[1] = FakeFormat{V4L2_PIX_FMT_GREY, {{640, 480}, {320, 240}}, 2};
  s.format_count = 2;
  return s;
}

void FakeV4l2Device::pushFrames(int n) {
  Device& d = device();
  std::lock_guard<std::mutex> lock(d.mutex);
  d.frames_pending += n;
  if (d.fd >= 0) produce(d);
}

void FakeV4l2Device::injectDqbufErrno(int err, int count) {
  Device& d = device();
  std::lock_guard<std::mutex> lock(d.mutex);
  if (d.fault_size == 8 || count <= 0) std::abort();
  d.faults[(d.fault_head + d.fault_size) % 8] = Fault{err, count};
  ++d.fault_size;
}

void FakeV4l2Device::shortNextFrame(std::uint32_t bytesused) {
  Device& d = device();
  std::lock_guard<std::mutex> lock(d.mutex);
  d.short_next = true;
  d.short_bytes = bytesused;
}

void FakeV4l2Device::errorFlagNextFrame() {
  Device& d = device();
  std::lock_guard<std::mutex> lock(d.mutex);
  d.error_next = true;
}

void FakeV4l2Device::unplug() {
  Device& d = device();
  std::lock_guard<std::mutex> lock(d.mutex);
  d.present = false;
  // A vanished device wakes its waiters (the kernel returns POLLERR); here
  // the eventfd turns readable and DQBUF then says ENODEV.
  if (d.fd >= 0) signalDone(d);
}

void FakeV4l2Device::replug() {
  Device& d = device();
  std::lock_guard<std::mutex> lock(d.mutex);
  d.present = true;
}

void FakeV4l2Device::setBusyAtOpen(bool busy) {
  Device& d = device();
  std::lock_guard<std::mutex> lock(d.mutex);
  d.busy_open = busy;
}

void FakeV4l2Device::setBusyStreaming(bool busy) {
  Device& d = device();
  std::lock_guard<std::mutex> lock(d.mutex);
  d.busy_streaming = busy;
}

FakeStats FakeV4l2Device::stats() {
  Device& d = device();
  std::lock_guard<std::mutex> lock(d.mutex);
  FakeStats s = d.stats;
  s.streaming = d.streaming;
  s.open = d.fd >= 0;
  return s;
}

}  // namespace didslam::test

// ---------------------------------------------------------------- syscall()
//
// libc's syscall() replaced for the whole test binary (exported so libv4l2
// and libv4lconvert bind to it). Every argument is read as a long, as libc
// does: six of them, whatever the call.
extern "C" long syscall(long number, ...) {
  va_list ap;
  va_start(ap, number);
  long a[6];
  for (long& v : a) v = va_arg(ap, long);
  va_end(ap);

  using didslam::test::Device;
  Device& d = didslam::test::device();
  {
    std::unique_lock<std::mutex> lock(d.mutex);
    const bool fake_fd = d.fd >= 0 && int(a[0]) == d.fd;
    switch (number) {
      case SYS_openat:
        if (didslam::test::isFakePath(d, reinterpret_cast<const char*>(a[1])))
          return didslam::test::fakeOpen(d, reinterpret_cast<const char*>(a[1]));
        break;
#ifdef SYS_open
      case SYS_open:
        if (didslam::test::isFakePath(d, reinterpret_cast<const char*>(a[0])))
          return didslam::test::fakeOpen(d, reinterpret_cast<const char*>(a[0]));
        break;
#endif
      case SYS_close:
        if (fake_fd) return didslam::test::fakeClose(d);
        break;
      case SYS_ioctl:
        if (fake_fd) return didslam::test::fakeIoctl(d, static_cast<unsigned int>(a[1]), reinterpret_cast<void*>(a[2]));
        break;
#ifdef SYS_mmap
      case SYS_mmap:
        if (d.fd >= 0 && int(a[4]) == d.fd)
          return didslam::test::fakeMmap(d, reinterpret_cast<void*>(a[0]), std::size_t(a[1]), int(a[2]), int(a[3]),
                                         static_cast<long long>(a[5]));
        break;
#endif
#ifdef SYS_mmap2
      case SYS_mmap2:
        // mmap2's offset counts 4096-byte units on every architecture that has it.
        if (d.fd >= 0 && int(a[4]) == d.fd)
          return didslam::test::fakeMmap(d, reinterpret_cast<void*>(a[0]), std::size_t(a[1]), int(a[2]), int(a[3]),
                                         static_cast<long long>(static_cast<unsigned long>(a[5])) * 4096);
        break;
#endif
      case SYS_munmap:
        didslam::test::forgetMapping(d, reinterpret_cast<void*>(a[0]));
        break;
      case SYS_read:
      case SYS_write:
        if (fake_fd) return didslam::test::failWith(EINVAL);  // no read()/write() I/O on this camera
        break;
      default:
        break;
    }
  }
  return didslam::test::realSyscall()(number, a[0], a[1], a[2], a[3], a[4], a[5]);
}
