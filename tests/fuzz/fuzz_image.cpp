// Fuzzes the image decoders (image_decoder.hpp). The first byte picks the
// decoder — detected from the bytes, or PGM / PNG / JPEG forced — so each
// decoder sees every input, not only those with its signature. A success
// must give a consistent image; any crash, leak or UB is the finding.
#include <didslam/file/image_decoder.hpp>

#include <cstdint>
#include <cstdlib>
#include <string>

using namespace didslam;
using namespace didslam::file;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const ImageFormat kChoice[4] = {ImageFormat::kUnknown, ImageFormat::kPgm, ImageFormat::kPng,
                                         ImageFormat::kJpeg};
  const ImageFormat format = kChoice[data[0] & 3];
  ImageDecoder decoder;
  // Keeps a header's claim of a huge image from spending the fuzzer's memory.
  decoder.setMaxPixels(4L << 20);
  GreyImage image;
  std::string error;
  const Status s = decoder.decodeMemory(data + 1, size - 1, format, "fuzz", &image, &error);
  if (s == Status::kOk) {
    if (image.width <= 0 || image.height <= 0 ||
        image.pixels.size() != std::size_t(image.width) * std::size_t(image.height))
      std::abort();
    // Touch every pixel: ASan checks the buffer really holds them.
    unsigned sum = 0;
    for (std::uint8_t p : image.pixels) sum += p;
    if (sum == 0xffffffffu) std::abort();
  } else if (error.empty() || error.find('\n') != std::string::npos) {
    std::abort();  // every error is one non-empty line
  }
  return 0;
}
