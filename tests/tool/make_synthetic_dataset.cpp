// Writes the built-in synthetic sequence (port_sim, as `didslam run` with no
// source renders it) as a TUM-layout dataset of PGM frames: rgb.txt,
// groundtruth.txt, calibration.txt, reference_points.txt, images/*.pgm. The
// dataset path of `didslam run` must then give the same trajectory as the
// in-memory sequence (run_dataset_test.sh).
//   make_synthetic_dataset <dir> <frames>
#include <didslam/sim/synthetic_camera.hpp>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <sys/stat.h>
#include <vector>

using namespace didslam;

namespace {

bool writePgm(const std::string& path, const GreyImageView& im) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  std::fprintf(f, "P5\n%d %d\n255\n", im.width, im.height);
  bool ok = true;
  for (int y = 0; y < im.height && ok; ++y)
    ok = std::fwrite(im.data + std::size_t(y) * im.stride, 1, std::size_t(im.width), f) ==
         std::size_t(im.width);
  return std::fclose(f) == 0 && ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: make_synthetic_dataset <dir> <frames>\n");
    return 2;
  }
  const std::string dir = argv[1];
  sim::SyntheticCameraConfig sc;
  sc.frame_count = std::atoi(argv[2]);
  std::vector<std::uint8_t> buffer(std::size_t(sc.width) * std::size_t(sc.height));
  sim::SyntheticCamera cam(sc, buffer.data(), buffer.size());
  CameraRequest req;
  req.width = sc.width;
  req.height = sc.height;
  req.fps = sc.fps;
  CameraFormat granted;
  if (cam.open() != Status::kOk || cam.configure(req, &granted) != Status::kOk ||
      cam.start() != Status::kOk) {
    std::fprintf(stderr, "make_synthetic_dataset: the synthetic camera did not start\n");
    return 1;
  }
  if ((mkdir(dir.c_str(), 0755) != 0 && errno != EEXIST) ||
      (mkdir((dir + "/images").c_str(), 0755) != 0 && errno != EEXIST)) {
    std::fprintf(stderr, "make_synthetic_dataset: cannot create %s\n", dir.c_str());
    return 1;
  }
  std::FILE* rgb = std::fopen((dir + "/rgb.txt").c_str(), "w");
  std::FILE* gt = std::fopen((dir + "/groundtruth.txt").c_str(), "w");
  std::FILE* calib = std::fopen((dir + "/calibration.txt").c_str(), "w");
  std::FILE* refs = std::fopen((dir + "/reference_points.txt").c_str(), "w");
  if (!rgb || !gt || !calib || !refs) {
    std::fprintf(stderr, "make_synthetic_dataset: cannot write into %s\n", dir.c_str());
    return 1;
  }
  // %.17g: the doubles read back are the ones the synthetic camera holds.
  const CameraIntrinsics<double> k = cam.intrinsics();
  std::fprintf(calib, "%d %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", k.width,
               k.height, k.fx, k.fy, k.cx, k.cy, k.k1, k.k2, k.p1, k.p2, k.k3);
  ReferencePoint<double> r[8];
  const int n = cam.referencePoints(r, 8);
  for (int j = 0; j < n; ++j)
    std::fprintf(refs, "%.17g %.17g %.17g %.17g %.17g\n", r[j].X_W.x(), r[j].X_W.y(),
                 r[j].X_W.z(), r[j].uv.x(), r[j].uv.y());
  int written = 0;
  for (;;) {
    Frame f;
    const Status st = cam.acquire(1000, &f);
    if (st == Status::kEndOfStream) break;
    if (st != Status::kOk) {
      std::fprintf(stderr, "make_synthetic_dataset: acquire: %s\n", toString(st));
      return 1;
    }
    char name[64];
    std::snprintf(name, sizeof name, "images/%06u.pgm", unsigned(f.sequence));
    const double t = double(f.timestamp_ns) * 1e-9;
    Pose<double> T;
    if (!writePgm(dir + "/" + name, f.image) || cam.groundTruth(int(f.sequence), &T) != Status::kOk) {
      std::fprintf(stderr, "make_synthetic_dataset: frame %u\n", unsigned(f.sequence));
      return 1;
    }
    static_cast<void>(cam.release());
    std::fprintf(rgb, "%.9f %s\n", t, name);
    // TUM: t tx ty tz qx qy qz qw; Pose stores q as w x y z.
    std::fprintf(gt, "%.9f %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", t, T.r_WC.x(), T.r_WC.y(),
                 T.r_WC.z(), T.q_WC(1), T.q_WC(2), T.q_WC(3), T.q_WC(0));
    ++written;
  }
  const bool closed = std::fclose(rgb) == 0 && std::fclose(gt) == 0 && std::fclose(calib) == 0 &&
                      std::fclose(refs) == 0;
  std::printf("make_synthetic_dataset: %d frames into %s\n", written, dir.c_str());
  return closed && written == sc.frame_count ? 0 : 1;
}
