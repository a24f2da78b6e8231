// JPEG through libjpeg (libjpeg-turbo's libjpeg62 API), delivered as grey.
//
// libjpeg reports errors through error_exit, which must not return: it
// longjmps back to readJpeg's setjmp. As in png_decoder.cpp, the function
// under setjmp creates no object with a destructor and everything it produces
// goes through the JpegSource/JpegResult structures; messages are formatted
// by its caller. libjpeg's warnings (msg_level -1: corrupt entropy data,
// premature end, extraneous bytes before a marker) jump too: a damaged frame
// is refused rather than delivered with grey blocks in it.
#include <string>

#include "image_formats.hpp"
#include "text_fields.hpp"

#if DIDSLAM_FILE_HAS_JPEG
#include <csetjmp>
#include <cstdio>
// jpeglib.h needs size_t and FILE declared before it.
#include <jpeglib.h>
#endif

namespace didslam::file::detail {

#if DIDSLAM_FILE_HAS_JPEG
namespace {

struct JpegErrorManager {
  jpeg_error_mgr base;  // first: libjpeg hands back a pointer to it
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

struct JpegResult {
  int width;
  int height;
  int channels;  // 1 (grey) or 3 (RGB)
  const std::uint8_t* samples;
};

enum JpegOutcome : int { kJpegOk = 0, kJpegCorrupt = 1, kJpegTooLarge = 2, kJpegUnsupported = 3 };

[[noreturn]] void jpegErrorExit(j_common_ptr cinfo) {
  JpegErrorManager* err = reinterpret_cast<JpegErrorManager*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, err->message);
  std::longjmp(err->jump, 1);
}

void jpegEmitMessage(j_common_ptr cinfo, int msg_level) {
  if (msg_level >= 0) return;  // trace messages
  JpegErrorManager* err = reinterpret_cast<JpegErrorManager*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, err->message);
  std::longjmp(err->jump, 1);
}

int readJpeg(jpeg_decompress_struct* cinfo, JpegErrorManager* err, const std::uint8_t* data, std::size_t size,
             const DecodeContext& ctx, JpegResult* result) {
  if (setjmp(err->jump)) return kJpegCorrupt;
  jpeg_create_decompress(cinfo);
  jpeg_mem_src(cinfo, const_cast<unsigned char*>(data), static_cast<unsigned long>(size));
  jpeg_read_header(cinfo, TRUE);
  result->width = int(cinfo->image_width);
  result->height = int(cinfo->image_height);
  if (cinfo->image_width > unsigned(kMaxImageSide) || cinfo->image_height > unsigned(kMaxImageSide) ||
      double(cinfo->image_width) * double(cinfo->image_height) > double(ctx.max_pixels))
    return kJpegTooLarge;
  switch (cinfo->jpeg_color_space) {
    case JCS_GRAYSCALE:
    case JCS_YCbCr:
      // libjpeg hands out Y itself: the encoder's Rec. 601 luma.
      cinfo->out_color_space = JCS_GRAYSCALE;
      result->channels = 1;
      break;
    case JCS_RGB:
      cinfo->out_color_space = JCS_RGB;
      result->channels = 3;
      break;
    default:
      return kJpegUnsupported;  // CMYK, YCCK, unknown
  }
  jpeg_start_decompress(cinfo);
  if (int(cinfo->output_components) != result->channels || cinfo->output_width != cinfo->image_width ||
      cinfo->output_height != cinfo->image_height)
    return kJpegUnsupported;
  const std::size_t row_bytes = std::size_t(cinfo->output_width) * std::size_t(result->channels);
  std::uint8_t* base = scratchOf(ctx, row_bytes * std::size_t(cinfo->output_height));
  while (cinfo->output_scanline < cinfo->output_height) {
    JSAMPROW row = base + std::size_t(cinfo->output_scanline) * row_bytes;
    if (jpeg_read_scanlines(cinfo, &row, 1) != 1) {
      // Only a suspending source returns 0 rows; the memory source never does.
      std::snprintf(err->message, sizeof err->message, "decoder stalled at row %u", cinfo->output_scanline);
      return kJpegCorrupt;
    }
  }
  // To EOI: warnings about data after the image (extraneous bytes) jump too.
  jpeg_finish_decompress(cinfo);
  result->samples = base;
  return kJpegOk;
}

}  // namespace

Status decodeJpeg(const std::uint8_t* data, std::size_t size, const DecodeContext& ctx, GreyImage* out,
                  std::string* error) {
  const std::string& name = *ctx.name;
  if (size < 3 || data[0] != 0xff || data[1] != 0xd8 || data[2] != 0xff) {
    *error = fileError(name, "not a JPEG file (no FF D8 FF start)");
    return Status::kBadData;
  }
  jpeg_decompress_struct cinfo{};  // zeroed: destroy is then safe whatever happened
  JpegErrorManager err;
  cinfo.err = jpeg_std_error(&err.base);
  err.base.error_exit = jpegErrorExit;
  err.base.emit_message = jpegEmitMessage;
  err.message[0] = '\0';
  JpegResult r{};
  const int outcome = readJpeg(&cinfo, &err, data, size, ctx, &r);
  if (outcome == kJpegOk) storeGrey(r.samples, r.width, r.height, r.channels, std::size_t(r.width) * r.channels, out);
  // Safe in any state: cinfo was zeroed, and create sets up its memory.
  jpeg_destroy_decompress(&cinfo);
  switch (outcome) {
    case kJpegOk: return Status::kOk;
    case kJpegTooLarge:
      *error = tooLargeError(ctx, long(r.width), long(r.height));
      return Status::kBadData;
    case kJpegUnsupported:
      *error = fileError(name, "CMYK/YCCK or unknown JPEG colour space is not supported");
      return Status::kUnsupportedFormat;
    default:
      *error = fileError(name, std::string("corrupt JPEG: ") + err.message);
      return Status::kBadData;
  }
}

#else  // no libjpeg in this build

Status decodeJpeg(const std::uint8_t*, std::size_t, const DecodeContext& ctx, GreyImage*, std::string* error) {
  *error = notBuiltError(ctx, "JPEG", "libjpeg");
  return Status::kUnsupportedFormat;
}

#endif

}  // namespace didslam::file::detail
