// The per-format decoders behind ImageDecoder (private).
//
// Each decodes `size` bytes at `data` into `scratch` (grown, never shrunk, so
// a decoder that sees frames of one size allocates once) and, only on
// success, copies the grey pixels into *out. Errors are "name: reason".
#pragma once

#include <didslam/file/image_decoder.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace didslam::file::detail {

struct DecodeContext {
  const std::string* name;              // for messages
  long max_pixels;                      // larger images are refused
  std::vector<std::uint8_t>* scratch;   // decoded samples
  std::vector<std::uint8_t*>* rows;     // row pointers (libpng)
};

Status decodePgm(const std::uint8_t* data, std::size_t size, const DecodeContext& ctx, GreyImage* out,
                 std::string* error);
Status decodePng(const std::uint8_t* data, std::size_t size, const DecodeContext& ctx, GreyImage* out,
                 std::string* error);
Status decodeJpeg(const std::uint8_t* data, std::size_t size, const DecodeContext& ctx, GreyImage* out,
                  std::string* error);

/// Rec. 601 luma in 8-bit fixed point (see image_decoder.hpp): the weights
/// sum to 256, so a grey colour keeps its value.
inline std::uint8_t lumaRec601(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  return static_cast<std::uint8_t>((77u * r + 150u * g + 29u * b + 128u) >> 8);
}

/// Writes the decoded image: `w` x `h` pixels of `channels` interleaved
/// samples (1 grey, 2 grey + alpha, 3 RGB, 4 RGBA) at `samples`, rows
/// `row_bytes` apart, converted to grey.
void storeGrey(const std::uint8_t* samples, int w, int h, int channels, std::size_t row_bytes, GreyImage* out);

/// "name: size WxH exceeds the limit of N pixels": a decoder's refusal of an
/// image larger than ctx.max_pixels.
std::string tooLargeError(const DecodeContext& ctx, long width, long height);

/// "name: FORMAT is not supported by this build (LIBRARY was not found at
/// configure time)": a decoder compiled without its library.
std::string notBuiltError(const DecodeContext& ctx, const char* format, const char* library);

/// Makes scratch hold at least n bytes (grows only) and returns its start.
std::uint8_t* scratchOf(const DecodeContext& ctx, std::size_t n);

}  // namespace didslam::file::detail
