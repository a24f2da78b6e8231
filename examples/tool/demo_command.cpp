// `didslam demo`: the filter on the built-in measurement-level simulation —
// known 3-D points, a 6-DoF trajectory drawn from the motion model, 1 px
// pixel noise — printing its error against the exact ground truth.
#include <didslam/filter.hpp>
#include <didslam/rotation.hpp>
#include <didslam/sim/measurement_sim.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "commands.hpp"
#include "option_parser.hpp"
#include "option_values.hpp"

using namespace didslam;

namespace {

constexpr int kMaxPoints = 64;
using Sim = sim::MeasurementSim<kMaxPoints>;

void demoHelp(std::FILE* out) {
  std::fprintf(out,
               "usage: didslam demo [--frames N] [--points N] [--seed N] [--double]\n"
               "Runs the EKF (float unless --double) on the built-in measurement-level\n"
               "simulation and prints position and orientation error against the truth.\n"
               "  --frames N   frames at 15 fps (default 150; the scene has no map management,\n"
               "               so its fixed points drift out of view after ~170 frames)\n"
               "  --points N   3-D points, all in the state (default 24, at most %d)\n"
               "  --seed N     scene and noise seed (default 1)\n",
               Config::kMaxFeatures < kMaxPoints ? Config::kMaxFeatures : kMaxPoints);
}

template <typename Cfg>
int runDemo(int frames, int points, unsigned long long seed) {
  using F = Filter<Cfg>;
  using S = typename F::Scalar;
  static F filter;  // ~0.25 MB (float) of fixed storage: static, never on the stack
  static Sim sim;
  static Measurement<S> meas[F::kMaxMeasurements];
  sim::MeasurementSimParams params;
  params.points = points;
  if (!sim.init(params, seed)) {
    std::fprintf(stderr, "didslam demo: bad simulation parameters\n");
    return 2;
  }
  CameraState<S> xv;
  CameraCovariance<S> P0;
  sim.initialEstimate<S>(xv, P0);
  Status st = filter.reset(xv, P0);
  for (int j = 0; j < points && st == Status::kOk; ++j) {
    Vec6<S> y;
    Mat6<S> Py;
    if (!sim.pointPrior<S>(j, y, Py)) st = Status::kDegenerate;
    else st = filter.addFeature(y, Mat<S, 6, 13>::Zero(), Py, nullptr);
  }
  if (st != Status::kOk) {
    std::fprintf(stderr, "didslam demo: filter start failed: %s\n", toString(st));
    return 1;
  }
  const CameraModel<S> camera = sim.camera<S>();
  std::printf("didslam demo: %s EKF, %d features, %d frames at %.0f fps, 1 px noise, seed %llu\n",
              sizeof(S) == 4 ? "float" : "double", points, frames, params.fps, seed);
  std::printf("%6s %8s %10s %12s %10s\n", "frame", "matched", "pos err mm", "rot err deg", "sigma mm");
  double sum_pos2 = 0, sum_rot2 = 0, total_us = 0;
  long matched_total = 0;
  for (int k = 1; k <= frames; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    sim.step();
    if (filter.predict(S(sim.dt()), sim.motionNoise<S>()) != Status::kOk) return 1;
    int m = 0;
    for (int i = 0; i < filter.featureCount(); ++i) {
      if (filter.predictMeasurement(i, camera, meas[m]) != Status::kOk) continue;
      Vec2<double> z;
      if (!sim.observe(i, 5.0, z)) continue;
      meas[m].z = z.cast<S>();
      meas[m].sigma_px = Vec2<S>::Constant(S(params.sigma_px));
      ++m;
    }
    if (m > 0) {
      st = filter.computeInnovation(meas, m);
      if (st == Status::kOk) st = filter.update(nullptr);
      if (st != Status::kOk) {
        std::fprintf(stderr, "didslam demo: update failed at frame %d: %s\n", k, toString(st));
        return 1;
      }
    }
    total_us += std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    matched_total += m;
    // Error against the truth: position, and the rotation of q_true^* ⊗ q_est.
    const CameraState<double>& truth = sim.truth();
    const Mat<double, 7, 1> pose = filter.cameraState().template head<7>().template cast<double>();
    const double pos = (pose.head<3>() - truth.head<3>()).norm();
    const Quat<double> qt = truth.segment<4>(StateLayout::kQ);
    const Quat<double> dq = quatMultiply<double>(Quat<double>(qt(0), -qt(1), -qt(2), -qt(3)),
                                                 Quat<double>(pose.segment<4>(StateLayout::kQ)));
    const double rot = rotationVectorFromQuat<double>(dq).norm();
    sum_pos2 += pos * pos;
    sum_rot2 += rot * rot;
    if (k % 25 == 0 || k == frames) {
      const auto P = filter.P();
      const double sigma = std::sqrt(double(P(0, 0) + P(1, 1) + P(2, 2)));
      std::printf("%6d %8d %10.2f %12.3f %10.2f\n", k, m, 1e3 * pos, 57.29578 * rot, 1e3 * sigma);
    }
  }
  std::printf("RMS error over %d frames: position %.2f mm, orientation %.3f deg; "
              "%.1f matches/frame; %.1f us/frame (filter + simulation)\n",
              frames, 1e3 * std::sqrt(sum_pos2 / frames), 57.29578 * std::sqrt(sum_rot2 / frames),
              double(matched_total) / frames, total_us / frames);
  return 0;
}

}  // namespace

int demoCommand(int argc, char** argv) {
  long frames = 150, points = 24, seed = 1;
  bool use_double = false;
  const long max_points = Config::kMaxFeatures < kMaxPoints ? Config::kMaxFeatures : kMaxPoints;
  const std::string points_reason = "--points takes a whole number from 1 to " + std::to_string(max_points);
  didslam::tool::OptionParser p("didslam demo", "try --help", demoHelp);
  p.flag("--double", [&] { use_double = true; });
  p.value("--frames", "--frames takes a whole number from 1 to 1000000",
          [&](const char* v) { return didslam::tool::parseWholeNumber(v, 1, 1000000, &frames); });
  p.value("--points", points_reason.c_str(),
          [&](const char* v) { return didslam::tool::parseWholeNumber(v, 1, max_points, &points); });
  p.value("--seed", "--seed takes a whole number from 0 to 2147483647",
          [&](const char* v) { return didslam::tool::parseWholeNumber(v, 0, 2147483647L, &seed); });
  if (const auto parsed = p.parse(argc, argv); parsed != didslam::tool::OptionParser::Parsed::kOk)
    return didslam::tool::exitStatusOf(parsed);
  return use_double ? runDemo<ConfigD>(int(frames), int(points), (unsigned long long)seed)
                    : runDemo<ConfigF>(int(frames), int(points), (unsigned long long)seed);
}
