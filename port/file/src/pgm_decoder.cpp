// Binary PGM (netpbm "P5"), 8-bit, read natively.
//
// Header: "P5", blanks/comments, width, blanks/comments, height,
// blanks/comments, maxval, exactly one blank, then width*height samples of
// one byte each (maxval < 256). A comment runs from '#' to the end of its line.
#include <string>

#include "image_formats.hpp"
#include "text_fields.hpp"

namespace didslam::file::detail {
namespace {

bool isSpace(std::uint8_t c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

// Skips blanks and comments, then reads a decimal number. False on the end
// of the data or a non-digit; *overflow when it has more than 9 digits.
bool headerNumber(const std::uint8_t* data, std::size_t size, std::size_t* pos, long* value, bool* overflow) {
  std::size_t i = *pos;
  while (i < size) {
    if (isSpace(data[i])) {
      ++i;
    } else if (data[i] == '#') {
      while (i < size && data[i] != '\n' && data[i] != '\r') ++i;
    } else {
      break;
    }
  }
  if (i >= size || data[i] < '0' || data[i] > '9') {
    *pos = i;
    return false;
  }
  long v = 0;
  int digits = 0;
  while (i < size && data[i] >= '0' && data[i] <= '9') {
    if (digits < 9) v = v * 10 + (data[i] - '0');  // 9 digits fit a 32-bit long
    ++digits;
    ++i;
  }
  *overflow = digits > 9;
  *value = v;
  *pos = i;
  return true;
}

const char* netpbmKind(std::uint8_t c) {
  switch (c) {
    case '1': return "ASCII bitmap (P1)";
    case '2': return "ASCII grey map (P2)";
    case '3': return "ASCII colour (P3)";
    case '4': return "binary bitmap (P4)";
    case '6': return "binary colour PPM (P6)";
    case '7': return "PAM (P7)";
    default: return "netpbm";
  }
}

}  // namespace

Status decodePgm(const std::uint8_t* data, std::size_t size, const DecodeContext& ctx, GreyImage* out,
                 std::string* error) {
  const std::string& name = *ctx.name;
  if (size < 2 || data[0] != 'P' || data[1] < '1' || data[1] > '7') {
    *error = fileError(name, "not a PGM file (no P5 magic)");
    return Status::kBadData;
  }
  if (data[1] != '5') {
    *error = fileError(name, std::string(netpbmKind(data[1])) + " is not supported, only binary 8-bit PGM (P5)");
    return Status::kUnsupportedFormat;
  }
  std::size_t pos = 2;
  if (pos < size && !isSpace(data[pos]) && data[pos] != '#') {
    *error = fileError(name, "no blank after the P5 magic");
    return Status::kBadData;
  }
  long field[3] = {0, 0, 0};
  static const char* const kFieldName[3] = {"width", "height", "maxval"};
  for (int f = 0; f < 3; ++f) {
    bool overflow = false;
    if (!headerNumber(data, size, &pos, &field[f], &overflow)) {
      *error = fileError(name, pos >= size ? std::string("truncated header (no ") + kFieldName[f] + ")"
                                           : std::string("header: ") + kFieldName[f] + " is not a number");
      return Status::kBadData;
    }
    if (overflow) {
      *error = fileError(name, std::string("header: ") + kFieldName[f] + " has more than 9 digits");
      return Status::kBadData;
    }
  }
  const long w = field[0], h = field[1], maxval = field[2];
  // Exactly one blank separates maxval from the samples.
  if (pos >= size) {
    *error = fileError(name, "truncated: no pixel data after the header");
    return Status::kBadData;
  }
  if (!isSpace(data[pos])) {
    *error = fileError(name, "header: no blank after maxval");
    return Status::kBadData;
  }
  ++pos;
  if (w < 1 || h < 1 || w > kMaxImageSide || h > kMaxImageSide) {
    *error = fileError(name, "header: size " + std::to_string(w) + "x" + std::to_string(h) + " out of 1.." +
                                 std::to_string(kMaxImageSide));
    return Status::kBadData;
  }
  if (w * h > ctx.max_pixels) {
    *error = fileError(name, "size " + std::to_string(w) + "x" + std::to_string(h) + " exceeds the limit of " +
                                 std::to_string(ctx.max_pixels) + " pixels");
    return Status::kBadData;
  }
  if (maxval < 1 || maxval > 65535) {
    *error = fileError(name, "header: maxval " + std::to_string(maxval) + " out of 1..65535");
    return Status::kBadData;
  }
  if (maxval > 255) {
    *error = fileError(name, "16-bit PGM (maxval " + std::to_string(maxval) + ") is not supported, only 8-bit");
    return Status::kUnsupportedFormat;
  }
  const std::size_t expected = std::size_t(w) * std::size_t(h);
  const std::size_t present = size - pos;
  if (present != expected) {
    // Fewer bytes: truncated. More: the header lies about the size (or the
    // file holds several images, which a frame must not).
    *error = fileError(name, std::string(present < expected ? "truncated: " : "size mismatch: ") + "the header says " +
                                 std::to_string(w) + "x" + std::to_string(h) + " (" + std::to_string(expected) +
                                 " bytes) but " + std::to_string(present) + " bytes follow it");
    return Status::kBadData;
  }
  const std::uint8_t* samples = data + pos;
  if (maxval == 255) {
    storeGrey(samples, int(w), int(h), 1, std::size_t(w), out);
    return Status::kOk;
  }
  // Scale 0..maxval to 0..255, rounding to nearest.
  std::uint8_t* scaled = scratchOf(ctx, expected);
  const unsigned m = unsigned(maxval);
  for (std::size_t i = 0; i < expected; ++i) {
    const unsigned v = samples[i];
    if (v > m) {
      *error = fileError(name, "sample " + std::to_string(v) + " at (" + std::to_string(i % std::size_t(w)) + ", " +
                                   std::to_string(i / std::size_t(w)) + ") exceeds maxval " + std::to_string(m));
      return Status::kBadData;
    }
    scaled[i] = static_cast<std::uint8_t>((v * 255u + m / 2u) / m);
  }
  storeGrey(scaled, int(w), int(h), 1, std::size_t(w), out);
  return Status::kOk;
}

}  // namespace didslam::file::detail
