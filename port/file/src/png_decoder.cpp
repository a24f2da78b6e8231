// PNG through libpng, delivered as grey 8-bit.
//
// libpng reports errors by longjmp to the setjmp of the caller. The function
// that calls setjmp (readPng) therefore creates no object with a destructor
// and keeps no local it reads after the jump: everything it produces goes
// through the PngInput/PngResult structures, and messages are formatted by
// its caller once it has returned.
#include <string>

#include "image_formats.hpp"
#include "text_fields.hpp"

#if DIDSLAM_FILE_HAS_PNG
#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#endif

namespace didslam::file::detail {

#if DIDSLAM_FILE_HAS_PNG
namespace {

struct PngInput {
  const std::uint8_t* data;
  std::size_t size;
  std::size_t pos;
  char message[200];
};

struct PngResult {
  int width;
  int height;
  int channels;
  std::size_t row_bytes;
  const std::uint8_t* samples;
};

enum PngOutcome : int { kPngOk = 0, kPngCorrupt = 1, kPngTooLarge = 2, kPngOddLayout = 3 };

void pngRead(png_structp png, png_bytep dst, png_size_t n) {
  PngInput* in = static_cast<PngInput*>(png_get_io_ptr(png));
  if (n > in->size - in->pos) png_error(png, "truncated: the file ends inside a chunk");
  std::memcpy(dst, in->data + in->pos, n);
  in->pos += n;
}

[[noreturn]] void pngError(png_structp png, png_const_charp message) {
  PngInput* in = static_cast<PngInput*>(png_get_error_ptr(png));
  std::snprintf(in->message, sizeof in->message, "%s", message != nullptr ? message : "unknown libpng error");
  png_longjmp(png, 1);
}

// libpng's warnings concern ancillary chunks (a bad CRC in a text chunk, an
// odd colour profile); the image itself is intact, so they are not errors.
void pngWarning(png_structp, png_const_charp) {}

// The libpng calls, under setjmp. Returns a PngOutcome; on kPngOk *result
// describes the decoded samples (in ctx.scratch).
int readPng(png_structp png, png_infop info, const DecodeContext& ctx, PngResult* result) {
  if (setjmp(png_jmpbuf(png))) return kPngCorrupt;
  png_set_user_limits(png, kMaxImageSide, kMaxImageSide);
  png_read_info(png, info);
  png_uint_32 w = 0, h = 0;
  int bit_depth = 0, color_type = 0;
  png_get_IHDR(png, info, &w, &h, &bit_depth, &color_type, nullptr, nullptr, nullptr);
  result->width = int(w);
  result->height = int(h);
  if (double(w) * double(h) > double(ctx.max_pixels)) return kPngTooLarge;
  // Everything to 8-bit grey or RGB: palettes expanded, low grey depths
  // scaled to 0..255, 16 bits rounded, alpha dropped (tRNS is never turned
  // into alpha, so it is ignored too).
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color_type == PNG_COLOR_TYPE_GRAY && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (bit_depth == 16) png_set_scale_16(png);
  if ((color_type & PNG_COLOR_MASK_ALPHA) != 0) png_set_strip_alpha(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  const int channels = png_get_channels(png, info);
  const std::size_t row_bytes = png_get_rowbytes(png, info);
  if ((channels != 1 && channels != 3) || png_get_bit_depth(png, info) != 8 ||
      row_bytes < std::size_t(w) * std::size_t(channels))
    return kPngOddLayout;
  std::uint8_t* base = scratchOf(ctx, row_bytes * std::size_t(h));
  if (ctx.rows->size() < std::size_t(h)) ctx.rows->resize(h);
  for (png_uint_32 y = 0; y < h; ++y) (*ctx.rows)[y] = base + std::size_t(y) * row_bytes;
  png_read_image(png, ctx.rows->data());
  // To IEND: a file cut after its image data is still a damaged file.
  png_read_end(png, nullptr);
  result->channels = channels;
  result->row_bytes = row_bytes;
  result->samples = base;
  return kPngOk;
}

}  // namespace

Status decodePng(const std::uint8_t* data, std::size_t size, const DecodeContext& ctx, GreyImage* out,
                 std::string* error) {
  const std::string& name = *ctx.name;
  if (size < 8 || png_sig_cmp(data, 0, 8) != 0) {
    *error = fileError(name, "not a PNG file (bad signature)");
    return Status::kBadData;
  }
  PngInput in{data, size, 0, {0}};
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &in, pngError, pngWarning);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    *error = fileError(name, "libpng could not start (out of memory)");
    return Status::kBadData;
  }
  png_set_read_fn(png, &in, pngRead);
  PngResult r{};
  const int outcome = readPng(png, info, ctx, &r);
  if (outcome == kPngOk) storeGrey(r.samples, r.width, r.height, r.channels, r.row_bytes, out);
  png_destroy_read_struct(&png, &info, nullptr);
  switch (outcome) {
    case kPngOk: return Status::kOk;
    case kPngTooLarge:
      *error = tooLargeError(ctx, long(r.width), long(r.height));
      return Status::kBadData;
    case kPngOddLayout:
      *error = fileError(name, "PNG layout libpng could not turn into 8-bit grey or RGB");
      return Status::kUnsupportedFormat;
    default:
      *error = fileError(name, std::string("corrupt PNG: ") + in.message);
      return Status::kBadData;
  }
}

#else  // no libpng in this build

Status decodePng(const std::uint8_t*, std::size_t, const DecodeContext& ctx, GreyImage*, std::string* error) {
  *error = notBuiltError(ctx, "PNG", "libpng");
  return Status::kUnsupportedFormat;
}

#endif

}  // namespace didslam::file::detail
