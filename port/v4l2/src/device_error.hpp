// errno of a failed device call -> Status and a one-line message (private to
// the V4L2 port). Messages are formatted into a caller's buffer: no heap.
#pragma once

#include <cstddef>
#include <cstdint>

#include <didslam/status.hpp>

namespace didslam::v4l2 {

/// Where the errno came from: opening the node, or an ioctl/mmap on it.
enum class ErrnoContext : std::uint8_t { kOpen, kDevice };

/// The status a failed call reports (see V4l2Camera's contract):
/// - kOpen: no such file/device or no permission -> kNotFound; not a V4L2
///   node (ENOTTY, EINVAL; ENOSYS under qemu-user) -> kUnsupportedFormat; anything else (EBUSY, EIO,
///   …) -> kDeviceLost.
/// - kDevice: the driver refused a request (EINVAL, ENOTTY) ->
///   kUnsupportedFormat; anything else (ENODEV, ENXIO, EIO, EBUSY, ENOMEM, …)
///   -> kDeviceLost.
Status statusOfErrno(int err, ErrnoContext context);

/// Writes "<device>: <call>: <description> (<ERRNAME>)[: <hint>]" into
/// out[0..capacity) (always NUL-terminated, truncated if needed) and returns
/// its length. The hint explains the errnos a user can act on (EBUSY,
/// EACCES, ENOTTY at open, ENODEV).
std::size_t formatErrno(char* out, std::size_t capacity, const char* device, const char* call,
                        int err, ErrnoContext context);

/// Writes "<device>: <call>: <text>" likewise.
std::size_t formatText(char* out, std::size_t capacity, const char* device, const char* call,
                       const char* text);

/// The four characters of a V4L2 fourcc, NUL-terminated; unprintable bytes
/// become '?'.
void fourccText(std::uint32_t fourcc, char out[5]);

}  // namespace didslam::v4l2
