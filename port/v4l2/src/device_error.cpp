// errno -> Status and message for the V4L2 port. glibc's strerrordesc_np and
// strerrorname_np return static strings (strerror may format into a
// per-thread buffer), so a failing frame costs no allocation.
#include "device_error.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace didslam::v4l2 {

Status statusOfErrno(int err, ErrnoContext context) {
  if (context == ErrnoContext::kOpen) {
    switch (err) {
      case ENOENT:
      case ENODEV:
      case ENXIO:
      case ENOTDIR:
      case ENAMETOOLONG:
      case ELOOP:
      case EACCES:
      case EPERM:
      case EISDIR:
        return Status::kNotFound;
      case ENOTTY:
      case EINVAL:
      case ENOSYS:  // qemu-user answers an ioctl it does not know this way
        return Status::kUnsupportedFormat;
      default:
        return Status::kDeviceLost;
    }
  }
  switch (err) {
    case EINVAL:
    case ENOTTY:
      return Status::kUnsupportedFormat;
    default:
      return Status::kDeviceLost;
  }
}

namespace {

const char* hintFor(int err, ErrnoContext context) {
  switch (err) {
    case EBUSY: return "another program is using the camera";
    case EACCES:
    case EPERM: return "no permission (is the user in group 'video'?)";
    case ENODEV:
    case ENXIO: return context == ErrnoContext::kOpen ? nullptr : "the camera was unplugged";
    case ENOTTY:
    case ENOSYS: return context == ErrnoContext::kOpen ? "not a V4L2 device" : nullptr;
    default: return nullptr;
  }
}

std::size_t clampLength(int n, std::size_t capacity) {
  if (n < 0 || capacity == 0) return 0;
  return std::size_t(n) < capacity ? std::size_t(n) : capacity - 1;
}

}  // namespace

std::size_t formatErrno(char* out, std::size_t capacity, const char* device, const char* call,
                        int err, ErrnoContext context) {
  const char* description = strerrordesc_np(err);
  const char* name = strerrorname_np(err);
  char unknown[24];
  if (name == nullptr) {
    std::snprintf(unknown, sizeof unknown, "errno %d", err);
    name = unknown;
  }
  if (description == nullptr) description = "unknown error";
  const char* hint = hintFor(err, context);
  const int n = hint != nullptr
                    ? std::snprintf(out, capacity, "%s: %s: %s (%s): %s", device, call, description, name, hint)
                    : std::snprintf(out, capacity, "%s: %s: %s (%s)", device, call, description, name);
  return clampLength(n, capacity);
}

std::size_t formatText(char* out, std::size_t capacity, const char* device, const char* call,
                       const char* text) {
  return clampLength(std::snprintf(out, capacity, "%s: %s: %s", device, call, text), capacity);
}

void fourccText(std::uint32_t fourcc, char out[5]) {
  for (int i = 0; i < 4; ++i) {
    const unsigned char c = static_cast<unsigned char>((fourcc >> (8 * i)) & 0xffu);
    out[i] = (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
  }
  out[4] = '\0';
}

}  // namespace didslam::v4l2
