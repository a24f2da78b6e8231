// Uses the installed ports: the file port decodes a PGM from memory, the
// V4L2 port reports a missing camera — each through its installed header
// and library (and the libraries they pass on).
#include <cstdio>
#include <cstring>

#if DIDSLAM_CONSUMER_HAS_FILE
#include <didslam/file/image_decoder.hpp>
#endif
#if DIDSLAM_CONSUMER_HAS_V4L2
#include <didslam/v4l2/v4l2_camera.hpp>
#endif

int main() {
  int failures = 0;
#if DIDSLAM_CONSUMER_HAS_FILE
  const char pgm[] = "P5\n2 1\n255\n\x10\x20";
  didslam::file::GreyImage image;
  std::string error;
  const didslam::Status st = didslam::file::decodeImageMemory(
      reinterpret_cast<const std::uint8_t*>(pgm), sizeof pgm - 1, &image, &error);
  const bool file_ok = st == didslam::Status::kOk && image.width == 2 && image.pixels[1] == 0x20;
  std::printf("didslam consumer: port_file %s\n", file_ok ? "decodes" : error.c_str());
  failures += file_ok ? 0 : 1;
#endif
#if DIDSLAM_CONSUMER_HAS_V4L2
  didslam::v4l2::V4l2Options options;
  options.device = "/nonexistent/video0";
  didslam::v4l2::V4l2Camera camera(options);
  const bool v4l2_ok = camera.open() == didslam::Status::kNotFound;
  std::printf("didslam consumer: port_v4l2 %s\n", v4l2_ok ? "reports a missing camera" : "FAILED");
  failures += v4l2_ok ? 0 : 1;
#endif
  std::printf(failures ? "didslam consumer ports: FAIL\n" : "didslam consumer ports: OK\n");
  return failures ? 1 : 0;
}
