// Writes the fuzzers' seed corpus: small valid (and a few broken) inputs for
// each target, one file each, into <out>/<fuzzer>/. Generated, so no binary
// fixture is committed; the images are encoded with libpng / libjpeg by the
// tests' own fixtures when the build has them.
#include <sys/stat.h>

#include <cstdio>
#include <string>
#include <vector>

#include "../port_file/fixtures.hpp"
#if DIDSLAM_SEEDS_HAVE_TOOL
#include "association_problem.hpp"
#include "engine_config.hpp"
#endif

using didslam::test::writeBytes;

namespace {

std::string g_out;
int g_written = 0;

void seed(const std::string& fuzzer, const std::string& name, const std::vector<std::uint8_t>& bytes) {
  ::mkdir((g_out + "/" + fuzzer).c_str(), 0755);
  if (writeBytes(g_out + "/" + fuzzer + "/" + name, bytes)) ++g_written;
}

void seedText(const std::string& fuzzer, const std::string& name, const std::string& text, int selector = -1) {
  std::vector<std::uint8_t> bytes;
  if (selector >= 0) bytes.push_back(std::uint8_t(selector));
  bytes.insert(bytes.end(), text.begin(), text.end());
  seed(fuzzer, name, bytes);
}

// An image seed: selector 0 (detect by the bytes) then the file.
void seedImage(const std::string& name, const std::vector<std::uint8_t>& file) {
  std::vector<std::uint8_t> bytes{0};
  bytes.insert(bytes.end(), file.begin(), file.end());
  seed("fuzz_image", name, bytes);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  g_out = argv[1];
  ::mkdir(g_out.c_str(), 0755);

  // Images.
  const auto grey = didslam::test::pattern(8, 6, 1);
  seedImage("pgm", didslam::test::encodePgm(8, 6, 255, grey, "seed"));
  seedImage("pgm_maxval15", didslam::test::encodePgm(8, 6, 15, std::vector<std::uint8_t>(48, 7)));
  const std::string tmp = g_out + "/.tmp_image";
#if DIDSLAM_TEST_HAS_PNG
  const auto rgb = didslam::test::pattern(8, 6, 3);
  if (didslam::test::writePng(tmp, 8, 6, PNG_COLOR_TYPE_GRAY, 8, grey)) seedImage("png_grey", didslam::test::readBytes(tmp));
  if (didslam::test::writePng(tmp, 8, 6, PNG_COLOR_TYPE_RGB, 8, rgb, {}, true))
    seedImage("png_rgb_interlaced", didslam::test::readBytes(tmp));
  std::vector<std::uint8_t> idx(48);
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = std::uint8_t(i % 4);
  if (didslam::test::writePng(tmp, 8, 6, PNG_COLOR_TYPE_PALETTE, 8, idx, {0, 0, 0, 255, 0, 0, 0, 255, 0, 9, 9, 9}))
    seedImage("png_palette", didslam::test::readBytes(tmp));
  std::vector<std::uint8_t> wide(96);
  for (std::size_t i = 0; i < wide.size(); ++i) wide[i] = std::uint8_t(i * 37);
  if (didslam::test::writePng(tmp, 8, 6, PNG_COLOR_TYPE_GRAY, 16, wide)) seedImage("png_16", didslam::test::readBytes(tmp));
#endif
#if DIDSLAM_TEST_HAS_JPEG
  const auto rgb16 = didslam::test::pattern(16, 16, 3);
  const auto grey16 = didslam::test::pattern(16, 16, 1);
  if (didslam::test::writeJpeg(tmp, 16, 16, 1, grey16, 90)) seedImage("jpeg_grey", didslam::test::readBytes(tmp));
  if (didslam::test::writeJpeg(tmp, 16, 16, 3, rgb16, 75, true))
    seedImage("jpeg_colour_progressive", didslam::test::readBytes(tmp));
#endif
  ::unlink(tmp.c_str());

  // Dataset indexes: selector byte 0 TUM list, 1 EuRoC csv, 2 times (for
  // data[0] / 6 frames), 3 sensor.yaml, 4 TUM trajectory, 5 EuRoC ground truth.
  seedText("fuzz_dataset_index", "tum_rgb", "# timestamp filename\n1305031102.175304 rgb/1.png\n1305031102.211214 rgb/2.png\n", 0);
  seedText("fuzz_dataset_index", "euroc_csv",
           "#timestamp [ns],filename\r\n1403636579763555584,1403636579763555584.png\r\n1403636579813555456,b.png\r\n", 1);
  seedText("fuzz_dataset_index", "times", "0\n0.05\n# c\n0.1\n", 2 + 6 * 3);
  seedText("fuzz_dataset_index", "sensor_yaml",
           "sensor_type: camera\nT_BS:\n  cols: 4\n  rows: 4\n  data: [0.0148655429818, -0.999880929698, "
           "0.00414029679422, -0.0216401454975,\n  0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768,\n"
           "  -0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949,\n  0.0, 0.0, 0.0, 1.0]\n"
           "rate_hz: 20\nresolution: [752, 480]\ncamera_model: pinhole\nintrinsics: [458.654, 457.296, 367.215, 248.375]\n"
           "distortion_model: radial-tangential\ndistortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, "
           "1.76187114e-05]\n",
           3);
  seedText("fuzz_dataset_index", "tum_traj", "# t tx ty tz qx qy qz qw\n0.0 1 2 3 0 0 0 1\n0.5 1 2 3 0 0 0.6 0.8\n", 4);
  seedText("fuzz_dataset_index", "euroc_gt",
           "#timestamp, p, q\n1403636580838555648,4.688319,-1.786938,0.783338,0.534108,-0.153029,-0.827383,-0.082152,"
           "-0.027876\n",
           5);

  seedText("fuzz_calibration", "vamr",
           "# width height fx fy cx cy k1 k2 p1 p2 k3\n752 480 420.506712 420.610940 355.208298 250.336787 -0.296609 "
           "0.080818 0 0 0\n");
  seedText("fuzz_reference_points", "vamr",
           "# X Y Z u v\n0 0 0 248.848 104.163\n0.32 0 0 562.635 124.030\n0.32 0.2 0 592.849 318.547\n"
           "0 0.2 0 205.675 298.232\n");

#if DIDSLAM_SEEDS_HAVE_TOOL
  // The tool's formats, written by the tool's own writers.
  {
    const std::string path = g_out + "/.tmp_config";
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (f != nullptr) {
      didslam::tool::writeEngineConfig(f, didslam::EngineParams<float>{});
      std::fclose(f);
      seed("fuzz_engine_config", "defaults", didslam::test::readBytes(path));
      ::unlink(path.c_str());
    }
    seedText("fuzz_engine_config", "short", "# a comment\nvalidator = jcbb\n");
  }
  {
    const double g[4] = {0.5, -0.25, 1.0, 2.0};
    const double S[16] = {2, 0.1, 0, 0, 0.1, 2, 0, 0, 0, 0, 1, 0.2, 0, 0, 0.2, 1};
    const std::string p = didslam::tool::formatAssociationProblem(2, g, S);
    seedText("fuzz_association_problem", "m2", "# one problem\n" + p);
    seedText("fuzz_association_problem", "m1_bad", "problem 1\ng 1 2\nS 1 0 0 nan\nend\n");
  }
#endif
  std::printf("fuzz seeds: %d files in %s\n", g_written, g_out.c_str());
  return g_written > 0 ? 0 : 1;
}
