// didslam_bench_marker: what a start-marker search costs (square_marker.hpp),
// on synthetic frames where the marker is in view and where it is not (the
// camera turned to a wall), at the paper's 424x240 and at 752x480: how often
// it is found, the detector's trace steps, and microseconds per call; under
// callgrind, instructions per call, mean and worst.
//   didslam_bench_marker
//   valgrind --tool=callgrind --instr-atstart=no --callgrind-out-file=cg.out \
//     didslam_bench_marker --callgrind cg.out
#include <didslam/rotation.hpp>
#include <didslam/sim/render.hpp>
#include <didslam/sim/synthetic_camera.hpp>
#include <didslam/square_marker.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <vector>

#include "callgrind_counter.hpp"

using namespace didslam;

namespace {

using S = float;
constexpr int kFrames = 30;  // of each set: every 10th frame of the hand-held path

std::uint8_t g_image[752 * 480];
std::uint8_t g_camera_buffer[752 * 480];
SquareMarkerDetector<S> g_detector;

// Frame `index` of the hand-held path at the given size, turned by yaw_rad
// about the camera's y axis; false when it cannot be rendered.
bool render(int width, int height, int index, double yaw_rad, GreyImageView* image,
            CameraIntrinsics<double>* intrinsics) {
  sim::SyntheticCameraConfig c;
  c.width = width;
  c.height = height;
  c.trajectory = sim::TrajectoryKind::kHandHeld;
  c.noise_sigma = 2.0;
  sim::SyntheticCamera cam(c, g_camera_buffer, sizeof g_camera_buffer);
  Pose<double> T_WC;
  if (cam.open() != Status::kOk || cam.groundTruth(index, &T_WC) != Status::kOk) return false;
  T_WC.q_WC = quatMultiply<double>(T_WC.q_WC, quatFromRotationVector<double>(Vec3<double>(0, yaw_rad, 0), nullptr));
  const sim::Scene scene(c.seed, c.switches);
  const MutableGreyImageView out{g_image, width, height, width};
  sim::RenderOptions options;
  options.noise_sigma = float(c.noise_sigma);
  options.noise_seed = c.seed;
  options.frame_index = std::uint32_t(index);
  if (sim::renderImage(scene, scene.frameState(std::uint32_t(index), double(index) / c.fps), cam.intrinsics(),
                       T_WC, out, options) != Status::kOk)
    return false;
  *image = out.view();
  *intrinsics = cam.intrinsics();
  return true;
}

// One set of frames: found / looked at, trace steps, us per call and, under
// callgrind, instructions per call.
bool runSet(const char* name, int width, int height, double yaw_rad, bench::CallgrindCounter& counter) {
  int found = 0, frames = 0;
  long long steps = 0, worst_steps = 0;
  std::vector<double> us;
  std::vector<long long> instructions;
  for (int k = 0; k < kFrames; ++k) {
    GreyImageView image;
    CameraIntrinsics<double> intrinsics;
    if (!render(width, height, 10 * k, yaw_rad, &image, &intrinsics)) return false;
    CameraModel<S> model;
    if (model.init(castIntrinsics<S>(intrinsics)) != Status::kOk ||
        g_detector.init(model, SquareMarkerParams{}) != Status::kOk)
      return false;
    SquareMarkerDetection<S> d;
    Status st = Status::kOk;
    const auto t0 = std::chrono::steady_clock::now();
    const auto detect = [&] { st = g_detector.detect(image, &d); };
    long long n = -1;
    if (counter.active()) n = counter.count(detect, true);
    else detect();
    const auto t1 = std::chrono::steady_clock::now();
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    if (n >= 0) instructions.push_back(n);
    found += st == Status::kOk ? 1 : 0;
    ++frames;
    steps += g_detector.stats().trace_steps;
    worst_steps = std::max<long long>(worst_steps, g_detector.stats().trace_steps);
  }
  std::sort(us.begin(), us.end());
  std::printf("%-34s %dx%d: found in %2d of %2d, trace steps mean %6lld worst %6lld, median %7.0f us",
              name, width, height, found, frames, steps / frames, worst_steps, us[us.size() / 2]);
  if (!instructions.empty()) {
    long long sum = 0, worst = 0;
    for (long long n : instructions) {
      sum += n;
      worst = std::max(worst, n);
    }
    std::printf(", instructions mean %.2f M worst %.2f M", double(sum) / double(instructions.size()) * 1e-6,
                double(worst) * 1e-6);
  }
  std::printf("\n");
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  const char* callgrind_out = nullptr;
  if (argc == 3 && std::strcmp(argv[1], "--callgrind") == 0) {
    callgrind_out = argv[2];
  } else if (argc != 1) {
    std::fprintf(stderr, "usage: didslam_bench_marker [--callgrind FILE]\n");
    return 2;
  }
  bench::CallgrindCounter counter(callgrind_out);
  if (callgrind_out && !counter.active()) {
    std::fprintf(stderr, "--callgrind: run me under valgrind --tool=callgrind --instr-atstart=no "
                         "--callgrind-out-file=%s\n", callgrind_out);
    return 2;
  }
  std::printf("didslam start marker, hand-held path frames 0, 10, ..., 290, 2 grey levels of noise; "
              "sizeof(SquareMarkerDetector<float>) = %zu B\n", sizeof(SquareMarkerDetector<S>));
  for (const int scale : {1, 2}) {
    const int w = scale == 1 ? 424 : 752, h = scale == 1 ? 240 : 480;
    if (!runSet("marker in view", w, h, 0.0, counter) || !runSet("turned 90 degrees (no marker)", w, h, 1.5708, counter)) {
      std::fprintf(stderr, "didslam_bench_marker: a frame could not be rendered\n");
      return 1;
    }
  }
  return 0;
}
