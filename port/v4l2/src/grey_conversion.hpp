// The grey routes of the V4L2 port (private): which camera formats become an
// 8-bit grey frame, how many bytes a frame of each needs, and the one copy
// the port does itself (YUYV's Y samples).
#pragma once

#include <cstdint>

namespace didslam::v4l2 {

/// Bytes per pixel of the first plane of GREY (1), YUYV (2) and YUV420 (1);
/// 0 for any other format.
int lumaBytesPerPixel(std::uint32_t fourcc);

/// The bytes a buffer must hold for the grey image to be read from it: the
/// last row ends at bytes_per_line * (height - 1) + width * bpp. A buffer
/// whose bytesused is below this is a short frame.
std::uint32_t greyBytesNeeded(std::uint32_t fourcc, int bytes_per_line, int width, int height);

/// Copies the Y samples of a YUYV frame (Y0 U Y1 V …, rows bytes_per_line
/// apart) into a packed grey image of width x height (stride = width).
void copyYuyvLuma(const std::uint8_t* yuyv, int bytes_per_line, int width, int height, std::uint8_t* grey);

}  // namespace didslam::v4l2
