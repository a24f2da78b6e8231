// Image decoding (image_decoder.hpp): pixel-exact PGM and PNG against what the
// test encoded, JPEG within a small tolerance, colour to grey, and every bad
// input named in issue 5 (missing, unreadable, truncated, corrupt, lying header).
#include <doctest/doctest.h>

#include <didslam/file/image_decoder.hpp>

#include <cstdlib>
#include <string>
#include <vector>

#include "fixtures.hpp"

using namespace didslam;
using namespace didslam::file;
using didslam::test::TempDir;

namespace {

// The worst absolute difference between two grey images of one size.
[[maybe_unused]] int maxDifference(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  int worst = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) worst = std::max(worst, std::abs(int(a[i]) - int(b[i])));
  return worst;
}

// An image the tests expect an error to leave untouched.
GreyImage sentinel() {
  GreyImage g;
  g.width = 3;
  g.height = 2;
  g.pixels = {1, 2, 3, 4, 5, 6};
  return g;
}

void checkUnchanged(const GreyImage& g) {
  CHECK(g.width == 3);
  CHECK(g.height == 2);
  CHECK(g.pixels == std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6});
}

}  // namespace

TEST_CASE("PGM: 8-bit P5 decodes pixel-exact, comments in the header") {
  TempDir dir;
  REQUIRE(dir.ok());
  const auto samples = test::pattern(37, 23, 1);
  REQUIRE(test::writeBytes(dir / "a.pgm", test::encodePgm(37, 23, 255, samples, "made by the test")));
  GreyImage img;
  std::string error;
  REQUIRE(decodeImageFile(dir / "a.pgm", &img, &error) == Status::kOk);
  CHECK(img.width == 37);
  CHECK(img.height == 23);
  CHECK(img.pixels == samples);
  const GreyImageView v = img.view();
  CHECK(v.valid());
  CHECK(v.at(5, 7) == samples[7 * 37 + 5]);
}

TEST_CASE("PGM: maxval below 255 is scaled with rounding") {
  std::vector<std::uint8_t> samples = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
  const auto bytes = test::encodePgm(4, 3, 11, samples);
  GreyImage img;
  std::string error;
  REQUIRE(decodeImageMemory(bytes.data(), bytes.size(), &img, &error) == Status::kOk);
  for (std::size_t i = 0; i < samples.size(); ++i)
    CHECK(img.pixels[i] == std::uint8_t((samples[i] * 255u + 5u) / 11u));
  CHECK(img.pixels[11] == 255);
  // A sample above maxval is corrupt.
  samples[6] = 12;
  const auto bad = test::encodePgm(4, 3, 11, samples);
  GreyImage out = sentinel();
  CHECK(decodeImageMemory(bad.data(), bad.size(), &out, &error) == Status::kBadData);
  CHECK(error.find("exceeds maxval") != std::string::npos);
  checkUnchanged(out);
}

TEST_CASE("PGM: a lying header, too short or too long, is refused with the sizes") {
  const auto samples = test::pattern(10, 10, 1);
  std::string error;
  GreyImage out = sentinel();
  // The header claims more pixels than follow: truncated.
  const auto too_big = test::encodePgm(10, 11, 255, samples);
  CHECK(decodeImageMemory(too_big.data(), too_big.size(), &out, &error) == Status::kBadData);
  CHECK(error.find("<memory>: truncated") == 0);
  CHECK(error.find("10x11") != std::string::npos);
  checkUnchanged(out);
  // The header claims fewer pixels than follow.
  const auto too_small = test::encodePgm(10, 9, 255, samples);
  CHECK(decodeImageMemory(too_small.data(), too_small.size(), &out, &error) == Status::kBadData);
  CHECK(error.find("size mismatch") != std::string::npos);
  checkUnchanged(out);
  // Header cut before maxval.
  const std::string cut = "P5\n10 10\n";
  CHECK(decodeImageMemory(reinterpret_cast<const std::uint8_t*>(cut.data()), cut.size(), &out, &error) ==
        Status::kBadData);
  CHECK(error.find("maxval") != std::string::npos);
  // Non-number and absurd sizes.
  const std::string letters = "P5\n10 ab\n255\n";
  CHECK(decodeImageMemory(reinterpret_cast<const std::uint8_t*>(letters.data()), letters.size(), &out, &error) ==
        Status::kBadData);
  CHECK(error.find("height is not a number") != std::string::npos);
  const std::string huge = "P5\n99999999999 1\n255\n";
  CHECK(decodeImageMemory(reinterpret_cast<const std::uint8_t*>(huge.data()), huge.size(), &out, &error) ==
        Status::kBadData);
  const std::string zero = "P5\n0 5\n255\n";
  CHECK(decodeImageMemory(reinterpret_cast<const std::uint8_t*>(zero.data()), zero.size(), &out, &error) ==
        Status::kBadData);
  checkUnchanged(out);
}

TEST_CASE("PGM: other netpbm kinds and 16-bit are kUnsupportedFormat, with the reason") {
  std::string error;
  GreyImage out = sentinel();
  const std::string ascii = "P2\n2 1\n255\n0 255\n";
  CHECK(decodeImageMemory(reinterpret_cast<const std::uint8_t*>(ascii.data()), ascii.size(), &out, &error) ==
        Status::kUnsupportedFormat);
  CHECK(error.find("P2") != std::string::npos);
  std::vector<std::uint8_t> wide(8, 0);
  const auto sixteen = test::encodePgm(2, 2, 65535, wide);
  CHECK(decodeImageMemory(sixteen.data(), sixteen.size(), &out, &error) == Status::kUnsupportedFormat);
  CHECK(error.find("16-bit") != std::string::npos);
  const std::string text = "hello, not an image";
  CHECK(decodeImageMemory(reinterpret_cast<const std::uint8_t*>(text.data()), text.size(), &out, &error) ==
        Status::kUnsupportedFormat);
  checkUnchanged(out);
}

TEST_CASE("missing, empty and unreadable files") {
  TempDir dir;
  REQUIRE(dir.ok());
  std::string error;
  GreyImage out = sentinel();
  CHECK(decodeImageFile(dir / "nope.pgm", &out, &error) == Status::kNotFound);
  CHECK(error.find(dir / "nope.pgm") == 0);
  CHECK(error.find("no such file") != std::string::npos);
  REQUIRE(test::writeBytes(dir / "empty.png", {}));
  CHECK(decodeImageFile(dir / "empty.png", &out, &error) == Status::kBadData);
  CHECK(error.find("empty") != std::string::npos);
  // A folder where a frame should be: opened but not readable as a file.
  REQUIRE(test::makeDir(dir / "folder.pgm"));
  CHECK(decodeImageFile(dir / "folder.pgm", &out, &error) == Status::kBadData);
  CHECK(error.find("folder") != std::string::npos);
  checkUnchanged(out);
  // No permission: only meaningful when not root (root reads anything).
  REQUIRE(test::writeBytes(dir / "locked.pgm", test::encodePgm(2, 2, 255, {1, 2, 3, 4})));
  REQUIRE(::chmod((dir / "locked.pgm").c_str(), 0) == 0);
  if (::geteuid() != 0) {
    CHECK(decodeImageFile(dir / "locked.pgm", &out, &error) == Status::kBadData);
    CHECK(error.find("cannot open") != std::string::npos);
    checkUnchanged(out);
  } else {
    MESSAGE("running as root: the no-permission case cannot be provoked, skipped");
  }
}

TEST_CASE("format detection and availability") {
  const std::uint8_t png_sig[8] = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
  const std::uint8_t jpeg_sig[3] = {0xff, 0xd8, 0xff};
  const std::uint8_t pgm_sig[2] = {'P', '5'};
  CHECK(detectImageFormat(png_sig, 8) == ImageFormat::kPng);
  CHECK(detectImageFormat(jpeg_sig, 3) == ImageFormat::kJpeg);
  CHECK(detectImageFormat(pgm_sig, 2) == ImageFormat::kPgm);
  CHECK(detectImageFormat(png_sig, 4) == ImageFormat::kUnknown);
  CHECK(imageFormatAvailable(ImageFormat::kPgm));
  CHECK(imageFormatAvailable(ImageFormat::kPng) == bool(DIDSLAM_TEST_HAS_PNG));
  CHECK(imageFormatAvailable(ImageFormat::kJpeg) == bool(DIDSLAM_TEST_HAS_JPEG));
  CHECK(!imageFormatAvailable(ImageFormat::kUnknown));
}

#if !DIDSLAM_TEST_HAS_PNG || !DIDSLAM_TEST_HAS_JPEG
TEST_CASE("codecs this build lacks are kUnsupportedFormat with a clear message") {
  std::string error;
  GreyImage out = sentinel();
#if !DIDSLAM_TEST_HAS_PNG
  MESSAGE("libpng absent in this build: PNG tests skipped, only its refusal is checked");
  const std::uint8_t png[16] = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a, 0, 0, 0, 13, 'I', 'H', 'D', 'R'};
  CHECK(decodeImageMemory(png, sizeof png, &out, &error) == Status::kUnsupportedFormat);
  CHECK(error.find("libpng was not found") != std::string::npos);
#endif
#if !DIDSLAM_TEST_HAS_JPEG
  MESSAGE("libjpeg absent in this build: JPEG tests skipped, only its refusal is checked");
  const std::uint8_t jpeg[4] = {0xff, 0xd8, 0xff, 0xe0};
  CHECK(decodeImageMemory(jpeg, sizeof jpeg, &out, &error) == Status::kUnsupportedFormat);
  CHECK(error.find("libjpeg was not found") != std::string::npos);
#endif
  checkUnchanged(out);
}
#endif

#if DIDSLAM_TEST_HAS_PNG
TEST_CASE("PNG: grey 8-bit, RGB, RGBA, grey+alpha, palette, 16-bit, 1-bit, interlaced") {
  TempDir dir;
  REQUIRE(dir.ok());
  const int w = 29, h = 17;
  std::string error;
  GreyImage img;

  SUBCASE("grey 8-bit is pixel-exact") {
    const auto s = test::pattern(w, h, 1);
    REQUIRE(test::writePng(dir / "g.png", w, h, PNG_COLOR_TYPE_GRAY, 8, s));
    REQUIRE(decodeImageFile(dir / "g.png", &img, &error) == Status::kOk);
    CHECK(img.width == w);
    CHECK(img.height == h);
    CHECK(img.pixels == s);
  }
  SUBCASE("interlaced grey is pixel-exact") {
    const auto s = test::pattern(w, h, 1, 7);
    REQUIRE(test::writePng(dir / "i.png", w, h, PNG_COLOR_TYPE_GRAY, 8, s, {}, true));
    REQUIRE(decodeImageFile(dir / "i.png", &img, &error) == Status::kOk);
    CHECK(img.pixels == s);
  }
  SUBCASE("RGB and RGBA become Rec. 601 luma; alpha is ignored") {
    for (int channels : {3, 4}) {
      const auto s = test::pattern(w, h, channels, unsigned(channels));
      REQUIRE(test::writePng(dir / "c.png", w, h, channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGB_ALPHA, 8, s));
      REQUIRE(decodeImageFile(dir / "c.png", &img, &error) == Status::kOk);
      std::vector<std::uint8_t> expected(std::size_t(w * h));
      for (std::size_t i = 0; i < expected.size(); ++i)
        expected[i] = test::luma(s[i * channels], s[i * channels + 1], s[i * channels + 2]);
      CHECK(img.pixels == expected);
    }
  }
  SUBCASE("grey + alpha gives the grey") {
    const auto s = test::pattern(w, h, 2);
    REQUIRE(test::writePng(dir / "ga.png", w, h, PNG_COLOR_TYPE_GRAY_ALPHA, 8, s));
    REQUIRE(decodeImageFile(dir / "ga.png", &img, &error) == Status::kOk);
    for (std::size_t i = 0; i < std::size_t(w * h); ++i) REQUIRE(img.pixels[i] == s[2 * i]);
  }
  SUBCASE("R = G = B keeps its value") {
    std::vector<std::uint8_t> s(std::size_t(w * h) * 3);
    for (std::size_t i = 0; i < std::size_t(w * h); ++i) s[3 * i] = s[3 * i + 1] = s[3 * i + 2] = std::uint8_t(i * 7);
    REQUIRE(test::writePng(dir / "rgbgrey.png", w, h, PNG_COLOR_TYPE_RGB, 8, s));
    REQUIRE(decodeImageFile(dir / "rgbgrey.png", &img, &error) == Status::kOk);
    for (std::size_t i = 0; i < std::size_t(w * h); ++i) REQUIRE(img.pixels[i] == std::uint8_t(i * 7));
  }
  SUBCASE("palette indices map to the luma of their colours") {
    std::vector<std::uint8_t> palette;
    for (int i = 0; i < 16; ++i) {
      palette.push_back(std::uint8_t(i * 16));
      palette.push_back(std::uint8_t(255 - i * 9));
      palette.push_back(std::uint8_t(i * 5 + 3));
    }
    std::vector<std::uint8_t> idx(std::size_t(w * h));
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = std::uint8_t((i * 5) % 16);
    REQUIRE(test::writePng(dir / "p.png", w, h, PNG_COLOR_TYPE_PALETTE, 8, idx, palette));
    REQUIRE(decodeImageFile(dir / "p.png", &img, &error) == Status::kOk);
    for (std::size_t i = 0; i < idx.size(); ++i) {
      const std::size_t p = std::size_t(idx[i]) * 3;
      REQUIRE(img.pixels[i] == test::luma(palette[p], palette[p + 1], palette[p + 2]));
    }
  }
  SUBCASE("16-bit grey is rounded to 8 bits") {
    std::vector<std::uint8_t> s(std::size_t(w * h) * 2);
    std::vector<std::uint8_t> expected(std::size_t(w * h));
    for (std::size_t i = 0; i < std::size_t(w * h); ++i) {
      const unsigned v = unsigned((i * 2311u) % 65536u);
      s[2 * i] = std::uint8_t(v >> 8);
      s[2 * i + 1] = std::uint8_t(v & 255);
      expected[i] = std::uint8_t((v * 255u + 32895u) / 65535u);  // libpng's png_set_scale_16 rounding
    }
    REQUIRE(test::writePng(dir / "w.png", w, h, PNG_COLOR_TYPE_GRAY, 16, s));
    REQUIRE(decodeImageFile(dir / "w.png", &img, &error) == Status::kOk);
    // png_set_scale_16 rounds to nearest; allow the last bit at exact halves.
    CHECK(maxDifference(img.pixels, expected) <= 1);
    int exact = 0;
    for (std::size_t i = 0; i < expected.size(); ++i) exact += img.pixels[i] == expected[i];
    CHECK(exact >= int(expected.size()) * 99 / 100);
  }
  SUBCASE("1-bit grey is expanded to 0 / 255") {
    std::vector<std::uint8_t> s(std::size_t(w * h));
    for (std::size_t i = 0; i < s.size(); ++i) s[i] = std::uint8_t((i / 3) % 2);
    REQUIRE(test::writePng(dir / "b.png", w, h, PNG_COLOR_TYPE_GRAY, 1, s));
    REQUIRE(decodeImageFile(dir / "b.png", &img, &error) == Status::kOk);
    for (std::size_t i = 0; i < s.size(); ++i) REQUIRE(img.pixels[i] == (s[i] ? 255 : 0));
  }
}

TEST_CASE("PNG: truncated and corrupt files are kBadData, named, output unchanged") {
  TempDir dir;
  REQUIRE(dir.ok());
  const auto s = test::pattern(64, 48, 1);
  REQUIRE(test::writePng(dir / "g.png", 64, 48, PNG_COLOR_TYPE_GRAY, 8, s));
  const auto whole = test::readBytes(dir / "g.png");
  REQUIRE(whole.size() > 100);
  std::string error;
  for (std::size_t keep : {std::size_t(8), std::size_t(20), whole.size() / 2, whole.size() - 12, whole.size() - 1}) {
    CAPTURE(keep);
    std::vector<std::uint8_t> cut(whole.begin(), whole.begin() + std::ptrdiff_t(keep));
    REQUIRE(test::writeBytes(dir / "cut.png", cut));
    GreyImage out = sentinel();
    CHECK(decodeImageFile(dir / "cut.png", &out, &error) == Status::kBadData);
    CHECK(error.find(dir / "cut.png") == 0);
    checkUnchanged(out);
  }
  // A flipped byte in the image data: the CRC catches it.
  std::vector<std::uint8_t> flipped = whole;
  flipped[whole.size() / 2] ^= 0x5a;
  GreyImage out = sentinel();
  CHECK(decodeImageMemory(flipped.data(), flipped.size(), &out, &error) == Status::kBadData);
  CHECK(error.find("corrupt PNG") != std::string::npos);
  checkUnchanged(out);
}

TEST_CASE("PNG and PGM: images above the pixel limit are refused before decoding") {
  TempDir dir;
  REQUIRE(dir.ok());
  const auto s = test::pattern(40, 30, 1);
  REQUIRE(test::writePng(dir / "g.png", 40, 30, PNG_COLOR_TYPE_GRAY, 8, s));
  ImageDecoder decoder;
  decoder.setMaxPixels(1000);
  GreyImage out = sentinel();
  std::string error;
  CHECK(decoder.decodeFile(dir / "g.png", &out, &error) == Status::kBadData);
  CHECK(error.find("exceeds the limit") != std::string::npos);
  const auto pgm = test::encodePgm(40, 30, 255, s);
  CHECK(decoder.decodeMemory(pgm.data(), pgm.size(), ImageFormat::kUnknown, "x.pgm", &out, &error) ==
        Status::kBadData);
  CHECK(error.find("x.pgm: size 40x30 exceeds") == 0);
  checkUnchanged(out);
}
#endif

#if DIDSLAM_TEST_HAS_JPEG
TEST_CASE("JPEG: grey at quality 100 within 2 grey levels; colour gives its luma") {
  TempDir dir;
  REQUIRE(dir.ok());
  const int w = 48, h = 40;
  std::string error;
  GreyImage img;
  for (bool progressive : {false, true}) {
    CAPTURE(progressive);
    const auto g = test::pattern(w, h, 1, 3);
    REQUIRE(test::writeJpeg(dir / "g.jpg", w, h, 1, g, 100, progressive));
    REQUIRE(decodeImageFile(dir / "g.jpg", &img, &error) == Status::kOk);
    CHECK(img.width == w);
    CHECK(img.height == h);
    // Quality 100 still quantises (by 1) and the DCT rounds: a level or two.
    CHECK(maxDifference(img.pixels, g) <= 2);

    const auto c = test::pattern(w, h, 3, 5);
    REQUIRE(test::writeJpeg(dir / "c.jpg", w, h, 3, c, 100, progressive));
    REQUIRE(decodeImageFile(dir / "c.jpg", &img, &error) == Status::kOk);
    std::vector<std::uint8_t> expected(std::size_t(w * h));
    for (std::size_t i = 0; i < expected.size(); ++i) expected[i] = test::luma(c[3 * i], c[3 * i + 1], c[3 * i + 2]);
    // Y is stored with the same weights; chroma subsampling does not touch it.
    CHECK(maxDifference(img.pixels, expected) <= 3);
  }
}

TEST_CASE("JPEG: garbage in the middle and truncation are kBadData, output unchanged") {
  TempDir dir;
  REQUIRE(dir.ok());
  const int w = 96, h = 64;
  const auto g = test::pattern(w, h, 3, 9);
  REQUIRE(test::writeJpeg(dir / "c.jpg", w, h, 3, g, 90));
  const auto whole = test::readBytes(dir / "c.jpg");
  REQUIRE(whole.size() > 600);
  std::string error;
  // Garbage inserted in the middle of the entropy-coded data.
  std::vector<std::uint8_t> garbage = whole;
  std::vector<std::uint8_t> junk;
  std::uint32_t s = 77;
  for (int i = 0; i < 200; ++i) {
    s = s * 1664525u + 1013904223u;
    junk.push_back(std::uint8_t(s >> 24));
  }
  garbage.insert(garbage.begin() + std::ptrdiff_t(whole.size() / 2), junk.begin(), junk.end());
  REQUIRE(test::writeBytes(dir / "garbage.jpg", garbage));
  GreyImage out = sentinel();
  CHECK(decodeImageFile(dir / "garbage.jpg", &out, &error) == Status::kBadData);
  CHECK(error.find(dir / "garbage.jpg") == 0);
  CHECK(error.find("corrupt JPEG") != std::string::npos);
  checkUnchanged(out);
  // Garbage overwriting the middle (same length).
  std::vector<std::uint8_t> overwritten = whole;
  for (std::size_t i = 0; i < junk.size(); ++i) overwritten[whole.size() / 2 + i] = junk[i];
  CHECK(decodeImageMemory(overwritten.data(), overwritten.size(), &out, &error) == Status::kBadData);
  checkUnchanged(out);
  // Cut at several places.
  for (std::size_t keep : {std::size_t(3), std::size_t(100), whole.size() / 2, whole.size() - 2}) {
    CAPTURE(keep);
    CHECK(decodeImageMemory(whole.data(), keep, &out, &error) == Status::kBadData);
    checkUnchanged(out);
  }
}
#endif

TEST_CASE("a decoder reuses its buffers: same-sized PGM frames allocate no new pixel storage") {
  ImageDecoder decoder;
  GreyImage img;
  std::string error;
  const auto a = test::encodePgm(30, 20, 255, test::pattern(30, 20, 1, 1));
  const auto b = test::encodePgm(30, 20, 255, test::pattern(30, 20, 1, 2));
  REQUIRE(decoder.decodeMemory(a.data(), a.size(), ImageFormat::kUnknown, "a", &img, &error) == Status::kOk);
  const std::uint8_t* storage = img.pixels.data();
  REQUIRE(decoder.decodeMemory(b.data(), b.size(), ImageFormat::kUnknown, "b", &img, &error) == Status::kOk);
  CHECK(img.pixels.data() == storage);
  CHECK(img.pixels == test::pattern(30, 20, 1, 2));
}
