// Image decoding for the file port (SPEC §12): PGM natively, PNG through
// libpng, JPEG through libjpeg, every one delivered as grey 8-bit.
//
// Formats (chosen by the file's first bytes, not by its name):
// - PGM: binary "P5" only, 8-bit (maxval 1..255; a maxval below 255 is
//   scaled to 0..255 with rounding), '#' comments in the header. Refused:
//   16-bit (maxval > 255, kUnsupportedFormat), ASCII "P2" and the other
//   netpbm kinds (kUnsupportedFormat), a header whose size disagrees with the
//   bytes that follow (fewer: truncated; more: a lying header) and samples
//   above maxval (kBadData).
// - PNG: grey, grey + alpha, RGB, RGBA, palette, 1/2/4/8/16 bits,
//   interlaced or not. Low bit depths are scaled to 0..255, 16-bit samples
//   are rounded to 8 bits, alpha (and tRNS) is ignored, gamma and colour
//   profiles are not applied (the samples are used as stored).
// - JPEG: baseline and progressive, grey, YCbCr and RGB; CMYK/YCCK is
//   kUnsupportedFormat. libjpeg's warnings (corrupt entropy data,
//   premature end of file, extraneous bytes) are errors here: a damaged
//   frame is reported, not delivered with grey blocks in it.
//
// Colour to grey: Rec. 601 luma, Y = (77 R + 150 G + 29 B + 128) >> 8 (the
// weights 0.299, 0.587, 0.114 in 8-bit fixed point; R = G = B = v gives v).
// A YCbCr JPEG gives its Y channel, which the encoder computed with the same
// weights.
//
// Errors: kNotFound (no such file), kBadData (unreadable, truncated,
// corrupt, too large), kUnsupportedFormat (not a PGM/PNG/JPEG, or a variant
// listed above as refused, or a codec this build lacks), kInvalidArgument
// (a null pointer). *error is one line, "name: reason". On any error the
// output image is left unchanged.
#pragma once

#include <didslam/image.hpp>
#include <didslam/status.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace didslam::file {

/// An owned grey 8-bit image: pixel (x, y) is pixels[y * width + x].
/// Invariant after a successful decode: width, height > 0 and
/// pixels.size() == width * height.
struct GreyImage {
  int width = 0;   ///< pixels
  int height = 0;  ///< pixels
  std::vector<std::uint8_t> pixels;

  /// A view of the pixels (stride = width), valid until the image changes.
  GreyImageView view() const { return GreyImageView{pixels.data(), width, height, width}; }
};

enum class ImageFormat : std::uint8_t { kUnknown, kPgm, kPng, kJpeg };

/// A static name ("PGM", "PNG", "JPEG", "unknown").
const char* toString(ImageFormat format);
/// The format by the first bytes: "P5" (any "P" + digit is reported as kPgm,
/// for a precise refusal), PNG's 8-byte signature, JPEG's FF D8 FF.
ImageFormat detectImageFormat(const std::uint8_t* data, std::size_t size);
/// Whether this build decodes the format (PGM always; PNG and JPEG when the
/// library was found at configure time).
bool imageFormatAvailable(ImageFormat format);

/// Largest image decoded by default: 8192 x 8192 pixels.
constexpr long kDefaultMaxImagePixels = 8192L * 8192L;
/// Largest width or height of any image.
constexpr int kMaxImageSide = 32767;

/// A decoder with reusable buffers: decoding frames of one size again and
/// again allocates nothing of its own after the first (libpng and libjpeg
/// still allocate their internal state per image).
class ImageDecoder {
 public:
  ImageDecoder() = default;

  /// Reads and decodes `path`. Errors as the file comment, messages start
  /// with the path.
  Status decodeFile(const std::string& path, GreyImage* out, std::string* error);
  /// Decodes `size` bytes at `data` (null only when size is 0). `format`
  /// kUnknown detects it; any other value forces that decoder (the fuzzers
  /// use this). Messages start with `name_for_errors`.
  Status decodeMemory(const std::uint8_t* data, std::size_t size, ImageFormat format,
                      const std::string& name_for_errors, GreyImage* out, std::string* error);

  /// Images of more pixels are refused (kBadData) before any pixel buffer is
  /// allocated. Values < 1 are taken as 1.
  void setMaxPixels(long max_pixels) { max_pixels_ = max_pixels < 1 ? 1 : max_pixels; }
  long maxPixels() const { return max_pixels_; }

 private:
  std::vector<std::uint8_t> file_bytes_;  // the encoded file
  std::vector<std::uint8_t> scratch_;     // decoded samples before grey conversion
  std::vector<std::uint8_t*> rows_;       // row pointers into scratch_ for libpng
  long max_pixels_ = kDefaultMaxImagePixels;
};

/// One-shot forms (a fresh decoder each call).
Status decodeImageFile(const std::string& path, GreyImage* out, std::string* error);
/// Messages start with "<memory>".
Status decodeImageMemory(const std::uint8_t* data, std::size_t size, GreyImage* out, std::string* error);

}  // namespace didslam::file
