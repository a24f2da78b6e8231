// Test fixtures for the file port: a temporary folder the test creates and
// removes, files written into it, and images encoded here — PGM by hand,
// PNG and JPEG through libpng and libjpeg where this build has them
// (DIDSLAM_TEST_HAS_PNG / DIDSLAM_TEST_HAS_JPEG). Nothing binary is committed.
#pragma once

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#if DIDSLAM_TEST_HAS_PNG
#include <png.h>
#endif
#if DIDSLAM_TEST_HAS_JPEG
#include <jpeglib.h>
#endif

namespace didslam::test {

/// A fresh folder under $TMPDIR (or /tmp), removed with its contents.
class TempDir {
 public:
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string pattern = std::string(base != nullptr && *base != '\0' ? base : "/tmp") + "/didslam_file_XXXXXX";
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    if (::mkdtemp(buf.data()) != nullptr) path_ = buf.data();
  }
  ~TempDir() {
    if (!path_.empty()) removeTree(path_);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }
  bool ok() const { return !path_.empty(); }

 private:
  static void removeTree(const std::string& p) {
    if (DIR* d = ::opendir(p.c_str())) {
      while (const dirent* e = ::readdir(d)) {
        const std::string n = e->d_name;
        if (n == "." || n == "..") continue;
        const std::string c = p + "/" + n;
        struct stat st {};
        if (::lstat(c.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
          ::chmod(c.c_str(), 0700);
          removeTree(c);
        } else {
          ::unlink(c.c_str());
        }
      }
      ::closedir(d);
    }
    ::rmdir(p.c_str());
  }
  std::string path_;
};

inline bool makeDir(const std::string& p) { return ::mkdir(p.c_str(), 0755) == 0; }

inline bool writeBytes(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return false;
  // fwrite's buffer must not be null, even for 0 bytes (an empty vector's data() may be).
  const bool ok = bytes.empty() || std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  return std::fclose(f) == 0 && ok;
}

inline bool writeText(const std::string& path, const std::string& text) {
  return writeBytes(path, std::vector<std::uint8_t>(text.begin(), text.end()));
}

/// A deterministic test pattern: w x h samples, `channels` interleaved,
/// every value 0..255 occurring (gradients plus a hash).
inline std::vector<std::uint8_t> pattern(int w, int h, int channels, unsigned seed = 1) {
  std::vector<std::uint8_t> p(std::size_t(w) * std::size_t(h) * std::size_t(channels));
  std::uint32_t s = seed * 2654435761u + 12345u;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c) {
        s = s * 1664525u + 1013904223u;
        // Mostly smooth (JPEG-friendly) with a little noise.
        const int v = (x * 255 / (w > 1 ? w - 1 : 1) + y * 97 / (h > 1 ? h - 1 : 1) + c * 60 + int(s >> 29)) & 255;
        p[(std::size_t(y) * std::size_t(w) + std::size_t(x)) * std::size_t(channels) + std::size_t(c)] =
            std::uint8_t(v);
      }
  return p;
}

/// A binary PGM (P5) with the given header numbers and samples.
inline std::vector<std::uint8_t> encodePgm(int w, int h, int maxval, const std::vector<std::uint8_t>& samples,
                                           const std::string& comment = "") {
  std::string header = "P5\n";
  if (!comment.empty()) header += "# " + comment + "\n";
  header += std::to_string(w) + " " + std::to_string(h) + "\n" + std::to_string(maxval) + "\n";
  std::vector<std::uint8_t> out(header.begin(), header.end());
  out.insert(out.end(), samples.begin(), samples.end());
  return out;
}

/// Rec. 601 luma as the decoder computes it (image_decoder.hpp).
inline std::uint8_t luma(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  return std::uint8_t((77u * r + 150u * g + 29u * b + 128u) >> 8);
}

#if DIDSLAM_TEST_HAS_PNG
/// PNG through libpng's simplified-free classic API. `samples` holds rows of
/// w * channels samples of bit_depth bits (16-bit: big-endian pairs; below 8:
/// one sample a byte, packed here). For PNG_COLOR_TYPE_PALETTE, `palette` is
/// RGB triples. False on any libpng error.
inline bool writePng(const std::string& path, int w, int h, int color_type, int bit_depth,
                     const std::vector<std::uint8_t>& samples, const std::vector<std::uint8_t>& palette = {},
                     bool interlace = false) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return false;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png != nullptr ? png_create_info_struct(png) : nullptr;
  bool ok = false;
  if (info != nullptr && setjmp(png_jmpbuf(png)) == 0) {
    png_init_io(png, f);
    png_set_IHDR(png, info, png_uint_32(w), png_uint_32(h), bit_depth, color_type,
                 interlace ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    std::vector<png_color> pal;
    for (std::size_t i = 0; i + 2 < palette.size(); i += 3) pal.push_back(png_color{palette[i], palette[i + 1], palette[i + 2]});
    if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_PLTE(png, info, pal.data(), int(pal.size()));
    png_write_info(png, info);
    if (bit_depth < 8) png_set_packing(png);
    const int channels = color_type == PNG_COLOR_TYPE_RGB ? 3 : color_type == PNG_COLOR_TYPE_RGB_ALPHA ? 4
                         : color_type == PNG_COLOR_TYPE_GRAY_ALPHA                       ? 2
                                                                                         : 1;
    const std::size_t row_bytes = std::size_t(w) * std::size_t(channels) * (bit_depth == 16 ? 2 : 1);
    std::vector<png_bytep> rows(static_cast<std::size_t>(h) + 0);
    for (int y = 0; y < h; ++y) rows[std::size_t(y)] = const_cast<png_bytep>(samples.data() + std::size_t(y) * row_bytes);
    png_write_image(png, rows.data());
    png_write_end(png, nullptr);
    ok = true;
  }
  png_destroy_write_struct(&png, &info);
  return std::fclose(f) == 0 && ok;
}
#endif

#if DIDSLAM_TEST_HAS_JPEG
/// JPEG through libjpeg: channels 1 (grey) or 3 (RGB, stored as YCbCr).
inline bool writeJpeg(const std::string& path, int w, int h, int channels, const std::vector<std::uint8_t>& samples,
                      int quality, bool progressive = false) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return false;
  jpeg_compress_struct cinfo;
  jpeg_error_mgr jerr;
  cinfo.err = jpeg_std_error(&jerr);  // errors exit: acceptable in a test fixture
  jpeg_create_compress(&cinfo);
  jpeg_stdio_dest(&cinfo, f);
  cinfo.image_width = JDIMENSION(w);
  cinfo.image_height = JDIMENSION(h);
  cinfo.input_components = channels;
  cinfo.in_color_space = channels == 1 ? JCS_GRAYSCALE : JCS_RGB;
  jpeg_set_defaults(&cinfo);
  jpeg_set_quality(&cinfo, quality, TRUE);
  if (progressive) jpeg_simple_progression(&cinfo);
  jpeg_start_compress(&cinfo, TRUE);
  while (cinfo.next_scanline < cinfo.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(samples.data() + std::size_t(cinfo.next_scanline) * std::size_t(w) * std::size_t(channels));
    jpeg_write_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_compress(&cinfo);
  jpeg_destroy_compress(&cinfo);
  return std::fclose(f) == 0;
}
#endif

inline std::vector<std::uint8_t> readBytes(const std::string& path) {
  std::vector<std::uint8_t> out;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return out;
  std::uint8_t buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out.insert(out.end(), buf, buf + n);
  std::fclose(f);
  return out;
}

}  // namespace didslam::test
