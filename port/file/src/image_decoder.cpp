// ImageDecoder: reads the file, picks the decoder by the first bytes.
#include <didslam/file/image_decoder.hpp>

#include <cstring>

#include "image_formats.hpp"
#include "read_file.hpp"
#include "text_fields.hpp"

namespace didslam::file {

const char* toString(ImageFormat format) {
  switch (format) {
    case ImageFormat::kPgm: return "PGM";
    case ImageFormat::kPng: return "PNG";
    case ImageFormat::kJpeg: return "JPEG";
    case ImageFormat::kUnknown: break;
  }
  return "unknown";
}

ImageFormat detectImageFormat(const std::uint8_t* data, std::size_t size) {
  static const std::uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
  if (data == nullptr) return ImageFormat::kUnknown;
  if (size >= 2 && data[0] == 'P' && data[1] >= '1' && data[1] <= '7') return ImageFormat::kPgm;
  if (size >= 8 && std::memcmp(data, kPngSignature, 8) == 0) return ImageFormat::kPng;
  if (size >= 3 && data[0] == 0xff && data[1] == 0xd8 && data[2] == 0xff) return ImageFormat::kJpeg;
  return ImageFormat::kUnknown;
}

bool imageFormatAvailable(ImageFormat format) {
  switch (format) {
    case ImageFormat::kPgm: return true;
#if DIDSLAM_FILE_HAS_PNG
    case ImageFormat::kPng: return true;
#endif
#if DIDSLAM_FILE_HAS_JPEG
    case ImageFormat::kJpeg: return true;
#endif
    default: return false;
  }
}

Status ImageDecoder::decodeFile(const std::string& path, GreyImage* out, std::string* error) {
  std::string ignored;
  std::string* err = error != nullptr ? error : &ignored;
  if (out == nullptr) {
    *err = detail::fileError(path, "no output image given");
    return Status::kInvalidArgument;
  }
  const Status s = detail::readFileBytes(path, &file_bytes_, err);
  if (s != Status::kOk) return s;
  return decodeMemory(file_bytes_.data(), file_bytes_.size(), ImageFormat::kUnknown, path, out, err);
}

Status ImageDecoder::decodeMemory(const std::uint8_t* data, std::size_t size, ImageFormat format,
                                  const std::string& name_for_errors, GreyImage* out, std::string* error) {
  std::string ignored;
  std::string* err = error != nullptr ? error : &ignored;
  if (out == nullptr || (data == nullptr && size != 0)) {
    *err = detail::fileError(name_for_errors, "no input or no output image given");
    return Status::kInvalidArgument;
  }
  if (size == 0) {
    *err = detail::fileError(name_for_errors, "empty file");
    return Status::kBadData;
  }
  if (format == ImageFormat::kUnknown) format = detectImageFormat(data, size);
  const detail::DecodeContext ctx{&name_for_errors, max_pixels_, &scratch_, &rows_};
  switch (format) {
    case ImageFormat::kPgm: return detail::decodePgm(data, size, ctx, out, err);
    case ImageFormat::kPng: return detail::decodePng(data, size, ctx, out, err);
    case ImageFormat::kJpeg: return detail::decodeJpeg(data, size, ctx, out, err);
    case ImageFormat::kUnknown: break;
  }
  *err = detail::fileError(name_for_errors, "not a PGM (P5), PNG or JPEG image");
  return Status::kUnsupportedFormat;
}

Status decodeImageFile(const std::string& path, GreyImage* out, std::string* error) {
  ImageDecoder decoder;
  return decoder.decodeFile(path, out, error);
}

Status decodeImageMemory(const std::uint8_t* data, std::size_t size, GreyImage* out, std::string* error) {
  ImageDecoder decoder;
  return decoder.decodeMemory(data, size, ImageFormat::kUnknown, "<memory>", out, error);
}

namespace detail {

std::uint8_t* scratchOf(const DecodeContext& ctx, std::size_t n) {
  if (ctx.scratch->size() < n) ctx.scratch->resize(n);
  return ctx.scratch->data();
}

std::string tooLargeError(const DecodeContext& ctx, long width, long height) {
  return fileError(*ctx.name, "size " + std::to_string(width) + "x" + std::to_string(height) +
                                  " exceeds the limit of " + std::to_string(ctx.max_pixels) + " pixels");
}

std::string notBuiltError(const DecodeContext& ctx, const char* format, const char* library) {
  return fileError(*ctx.name, std::string(format) + " is not supported by this build (" + library +
                                  " was not found at configure time)");
}

void storeGrey(const std::uint8_t* samples, int w, int h, int channels, std::size_t row_bytes, GreyImage* out) {
  const std::size_t n = std::size_t(w) * std::size_t(h);
  // resize within the capacity a previous frame left allocates nothing.
  out->pixels.resize(n);
  std::uint8_t* dst = out->pixels.data();
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* row = samples + std::size_t(y) * row_bytes;
    std::uint8_t* d = dst + std::size_t(y) * std::size_t(w);
    switch (channels) {
      case 1: std::memcpy(d, row, std::size_t(w)); break;
      case 2:
        for (int x = 0; x < w; ++x) d[x] = row[2 * x];
        break;
      case 3:
        for (int x = 0; x < w; ++x) d[x] = lumaRec601(row[3 * x], row[3 * x + 1], row[3 * x + 2]);
        break;
      default:
        for (int x = 0; x < w; ++x) d[x] = lumaRec601(row[4 * x], row[4 * x + 1], row[4 * x + 2]);
        break;
    }
  }
  out->width = w;
  out->height = h;
}

}  // namespace detail
}  // namespace didslam::file
