// run.png (examples/tool/run_plot.hpp, png_writer.hpp): the encoder's
// checksums against their published check values, and every PNG it writes
// decoded here chunk by chunk — signature, CRCs, IHDR, the zlib stream's
// stored blocks and Adler-32 — back to the pixels it was given.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "plot_raster.hpp"
#include "png_writer.hpp"
#include "run_plot.hpp"

using namespace didslam::tool;

namespace {

std::uint32_t be32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) << 24 | std::uint32_t(p[1]) << 16 | std::uint32_t(p[2]) << 8 | p[3];
}

// A strict decoder of what encodePng writes (palette, depth 8, stored
// deflate, filter 0); false with *why on the first thing that is not a valid
// PNG of that kind.
bool decodePng(const std::vector<std::uint8_t>& png, IndexedImage* out, std::string* why) {
  static const std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (png.size() < 8 || std::memcmp(png.data(), kSignature, 8) != 0)
    return *why = "signature", false;
  std::vector<std::uint8_t> idat;
  bool seen_ihdr = false, seen_iend = false;
  std::size_t at = 8;
  while (at < png.size() && !seen_iend) {
    if (png.size() - at < 12) return *why = "truncated chunk", false;
    const std::uint32_t len = be32(&png[at]);
    if (png.size() - at - 12 < len) return *why = "chunk length", false;
    const std::string type(reinterpret_cast<const char*>(&png[at + 4]), 4);
    const std::uint8_t* data = &png[at + 8];
    if (crc32(&png[at + 4], 4 + len) != be32(data + len)) return *why = "CRC of " + type, false;
    if (type == "IHDR") {
      if (len != 13 || seen_ihdr || at != 8) return *why = "IHDR", false;
      out->width = int(be32(data));
      out->height = int(be32(data + 4));
      if (data[8] != 8 || data[9] != 3 || data[10] != 0 || data[11] != 0 || data[12] != 0)
        return *why = "IHDR depth/colour/method", false;
      seen_ihdr = true;
    } else if (type == "PLTE") {
      if (len % 3 != 0 || len == 0 || len > 768) return *why = "PLTE", false;
      out->palette.clear();
      for (std::uint32_t i = 0; i < len; i += 3)
        out->palette.push_back({data[i], data[i + 1], data[i + 2]});
    } else if (type == "IDAT") {
      idat.insert(idat.end(), data, data + len);
    } else if (type == "IEND") {
      seen_iend = len == 0;
    }
    at += 12 + len;
  }
  if (!seen_ihdr || !seen_iend || at != png.size()) return *why = "chunk order", false;
  // zlib: header, stored blocks, Adler-32 of the inflated bytes.
  if (idat.size() < 6 || (idat[0] & 0x0F) != 8 || (idat[0] * 256 + idat[1]) % 31 != 0 ||
      (idat[1] & 0x20))
    return *why = "zlib header", false;
  std::vector<std::uint8_t> raw;
  std::size_t z = 2;
  for (bool last = false; !last;) {
    if (idat.size() - z < 5) return *why = "deflate block header", false;
    last = idat[z] & 1;
    if ((idat[z] >> 1) != 0) return *why = "not a stored block", false;
    const unsigned len = idat[z + 1] | unsigned(idat[z + 2]) << 8;
    const unsigned nlen = idat[z + 3] | unsigned(idat[z + 4]) << 8;
    if ((len ^ 0xFFFFu) != nlen || idat.size() - z - 5 < len) return *why = "LEN/NLEN", false;
    raw.insert(raw.end(), idat.begin() + long(z + 5), idat.begin() + long(z + 5 + len));
    z += 5 + len;
  }
  if (idat.size() - z != 4 || be32(&idat[z]) != adler32(raw.data(), raw.size()))
    return *why = "Adler-32", false;
  const std::size_t w = std::size_t(out->width), h = std::size_t(out->height);
  if (raw.size() != h * (w + 1)) return *why = "image data size", false;
  out->pixels.clear();
  for (std::size_t y = 0; y < h; ++y) {
    if (raw[y * (w + 1)] != 0) return *why = "filter type", false;
    out->pixels.insert(out->pixels.end(), raw.begin() + long(y * (w + 1) + 1),
                       raw.begin() + long((y + 1) * (w + 1)));
  }
  for (std::uint8_t p : out->pixels)
    if (p >= out->palette.size()) return *why = "index outside the palette", false;
  return true;
}

std::vector<std::uint8_t> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string scratchDir(const char* name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace

TEST_CASE("crc32 and adler32 give their check values") {
  const auto* digits = reinterpret_cast<const std::uint8_t*>("123456789");
  CHECK(crc32(digits, 9) == 0xCBF43926u);
  CHECK(crc32(digits + 4, 5, crc32(digits, 4)) == 0xCBF43926u);  // continued
  const auto* word = reinterpret_cast<const std::uint8_t*>("Wikipedia");
  CHECK(adler32(word, 9) == 0x11E60398u);
  CHECK(crc32(nullptr, 0) == 0u);
  CHECK(adler32(nullptr, 0) == 1u);
}

TEST_CASE("encodePng round-trips through a strict decoder, over several stored blocks") {
  for (const auto& [w, h] : {std::pair{1, 1}, std::pair{3, 2}, std::pair{300, 300}}) {
    CAPTURE(w);
    IndexedImage img;
    img.width = w;
    img.height = h;
    img.palette = {{0, 0, 0}, {255, 0, 0}, {0, 255, 0}, {1, 2, 3}};
    for (int i = 0; i < w * h; ++i) img.pixels.push_back(std::uint8_t((i * 7 + i / w) % 4));
    const std::vector<std::uint8_t> png = encodePng(img);
    IndexedImage back;
    std::string why;
    REQUIRE_MESSAGE(decodePng(png, &back, &why), why);
    CHECK(back.width == w);
    CHECK(back.height == h);
    CHECK(back.pixels == img.pixels);
    REQUIRE(back.palette.size() == img.palette.size());
    CHECK(back.palette[3].b == 3);
  }
}

TEST_CASE("encodePng refuses an inconsistent image, and the decoder catches a flipped bit") {
  IndexedImage img;
  img.width = 2;
  img.height = 2;
  img.palette = {{0, 0, 0}, {9, 9, 9}};
  img.pixels = {0, 1, 1};
  CHECK(encodePng(img).empty());  // too few pixels
  img.pixels = {0, 1, 1, 2};
  CHECK(encodePng(img).empty());  // 2 is outside the palette
  img.pixels = {0, 1, 1, 0};
  std::vector<std::uint8_t> png = encodePng(img);
  IndexedImage back;
  std::string why;
  REQUIRE(decodePng(png, &back, &why));
  png[png.size() - 20] ^= 0x04;  // inside IDAT
  CHECK_FALSE(decodePng(png, &back, &why));
}

TEST_CASE("run.png of a run folder: a valid 1200x800 PNG with the three panels drawn") {
  const std::string dir = scratchDir("didslam_test_run_plot");
  {
    std::ofstream tum(dir + "/trajectory.tum"), gt(dir + "/groundtruth.tum");
    std::ofstream csv(dir + "/frames.csv");
    tum << "# t tx ty tz qx qy qz qw\n";
    csv << "frame,time_s,status,state,predicted,matched,rejected,features\n";
    for (int i = 0; i < 100; ++i) {
      const double t = 5 + 0.05 * i, x = 0.02 * i, y = 0.3 * std::sin(0.05 * i);
      gt << t << ' ' << x << ' ' << y << " 1 0 0 0 1\n";
      tum << t << ' ' << x + 0.001 * i << ' ' << y << " 1 0 0 0 1\n";
      csv << i << ',' << t << ",ok," << (i == 0 ? "init" : i > 80 ? "lost" : "ok") << ",20,"
          << (i > 80 ? 0 : 18) << ',' << (i % 10 == 0 ? 2 : 0) << ",20\n";
    }
    csv << "100,10.0,bad data,,0,0,0,0\n";  // a skipped frame is not plotted
  }
  RunPlotData data;
  std::string error;
  REQUIRE_MESSAGE(readRunPlotData(dir, "", &data, &error), error);
  CHECK(data.estimate.size() == 100);
  CHECK(data.ground_truth.size() == 100);
  REQUIRE(data.frames.size() == 100);
  CHECK(data.frames[10].rejected == 2);
  CHECK_FALSE(data.frames[90].ok);

  REQUIRE_MESSAGE(plotRunFolder(dir, {}, &error), error);
  IndexedImage img;
  std::string why;
  REQUIRE_MESSAGE(decodePng(readBytes(dir + "/run.png"), &img, &why), why);
  CHECK(img.width == kRunPlotWidth);
  CHECK(img.height == kRunPlotHeight);
  auto count = [&](std::uint8_t c, int x0, int x1) {  // pixels of colour c in columns [x0, x1)
    int n = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = x0; x < x1; ++x) n += img.pixels[std::size_t(y * img.width + x)] == c;
    return n;
  };
  CHECK(count(kBlue, 100, 560) > 500);    // the estimate in the trajectory panel
  CHECK(count(kBlack, 100, 560) > 500);   // ground truth and axes
  CHECK(count(kRed, 700, 1170) > 200);    // the error curve and the rejection bars
  CHECK(count(kShade, 700, 1170) > 1000); // the lost frames
  std::filesystem::remove_all(dir);
}

TEST_CASE("readRunPlotData names the file and line it cannot read") {
  const std::string dir = scratchDir("didslam_test_run_plot_bad");
  RunPlotData data;
  std::string error;
  CHECK_FALSE(readRunPlotData(dir, "", &data, &error));
  CHECK(error.find("trajectory.tum") != std::string::npos);
  std::ofstream(dir + "/trajectory.tum") << "1 2 3\n";
  CHECK_FALSE(readRunPlotData(dir, "", &data, &error));
  CHECK(error.find("trajectory.tum:1") != std::string::npos);
  std::filesystem::remove_all(dir);
}
