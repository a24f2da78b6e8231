// The filter against ground truth: Monte-Carlo NEES of the camera pose on the
// measurement-level simulation, and convergence of the pose error.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "support/slow_build.hpp"
#include "support/sim_run.hpp"

using namespace didslam;
using namespace didslam::test;

namespace {

/// chi2 quantile by the Wilson–Hilferty cube-root approximation, accurate to
/// well under 0.1 % for the hundreds of degrees of freedom used here — an
/// independent reference, not the library's own table.
double chi2QuantileWH(double p, double dof) {
  // Standard normal quantile by Acklam's rational approximation (|err| < 1.2e-9).
  const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                      1.383577518672690e+02, -3.066479806614716e+01, 2.506628277459239e+00};
  const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                      6.680131188771972e+01, -1.328068155288572e+01};
  const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                      -2.549732539343734e+00, 4.374664141464968e+00, 2.938163982698783e+00};
  const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                      3.754408661907416e+00};
  double z;
  if (p < 0.02425) {
    const double q = std::sqrt(-2 * std::log(p));
    z = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else if (p > 1 - 0.02425) {
    const double q = std::sqrt(-2 * std::log(1 - p));
    z = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else {
    const double q = p - 0.5, r = q * q;
    z = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  }
  const double h = 2.0 / (9.0 * dof);
  const double t = 1.0 - h + z * std::sqrt(h);
  return dof * t * t * t;
}

struct Consistency {
  double lo = 0, hi = 0;      ///< 95 % band of the ANEES
  double mean_anees = 0;      ///< ANEES averaged over the frames
  double frac_inside = 0;     ///< frames whose ANEES is inside the band
  double rms_pos_first = 0, rms_pos_last = 0;  ///< m
  double rms_rot_first = 0, rms_rot_last = 0;  ///< rad
};

template <typename Cfg>
Consistency monteCarlo(int runs, int steps, double filter_sigma_px = 0) {
  using F = Filter<Cfg>;
  using S = typename F::Scalar;
  auto filter = std::make_unique<F>();
  auto sim = std::make_unique<Sim>();
  auto meas = std::make_unique<Measurement<S>[]>(F::kMaxMeasurements);
  sim::MeasurementSimParams params;
  std::unique_ptr<double[]> anees(new double[steps + 1]());
  std::unique_ptr<double[]> pos2(new double[steps + 1]()), rot2(new double[steps + 1]());
  long measurements = 0;
  for (int run = 0; run < runs; ++run) {
    REQUIRE(startRun(*filter, *sim, params, 1000u + unsigned(run)) == Status::kOk);
    const CameraModel<S> camera = sim->camera<S>();
    for (int k = 0; k <= steps; ++k) {
      if (k > 0) {
        const int m = stepRun(*filter, *sim, camera, meas.get(), filter_sigma_px);
        REQUIRE(m >= 0);
        measurements += m;
      }
      const PoseScore<F> s = scorePose(*filter, sim->truth());
      anees[k] += s.nees / runs;
      pos2[k] += s.position_error * s.position_error / runs;
      rot2[k] += s.orientation_error * s.orientation_error / runs;
    }
  }
  // 95 % two-sided band of the average of `runs` chi2(6) variables.
  const double lo = chi2QuantileWH(0.025, 6.0 * runs) / runs;
  const double hi = chi2QuantileWH(0.975, 6.0 * runs) / runs;
  int inside = 0;
  double mean_anees = 0;
  for (int k = 1; k <= steps; ++k) {
    inside += anees[k] >= lo && anees[k] <= hi;
    mean_anees += anees[k] / steps;
  }
  Consistency c;
  c.lo = lo;
  c.hi = hi;
  c.mean_anees = mean_anees;
  c.frac_inside = double(inside) / steps;
  c.rms_pos_first = std::sqrt(pos2[0]);
  c.rms_pos_last = std::sqrt(pos2[steps]);
  c.rms_rot_first = std::sqrt(rot2[0]);
  c.rms_rot_last = std::sqrt(rot2[steps]);
  std::printf("[%s, filter sigma %.1f px] %d runs x %d frames, %.1f measurements/frame: "
              "ANEES band [%.2f, %.2f], mean ANEES %.2f, %.0f %% of frames inside; "
              "RMS position %.2f -> %.2f mm, RMS orientation %.3f -> %.3f deg\n",
              sizeof(S) == 4 ? "float" : "double",
              filter_sigma_px > 0 ? filter_sigma_px : params.sigma_px, runs, steps,
              double(measurements) / (double(runs) * steps), lo, hi, mean_anees,
              100 * c.frac_inside, 1e3 * c.rms_pos_first, 1e3 * c.rms_pos_last,
              57.29578 * c.rms_rot_first, 57.29578 * c.rms_rot_last);
  for (int k = 0; k <= steps; k += 10)
    std::printf("  frame %2d: ANEES %.2f, RMS position %.2f mm, RMS orientation %.3f deg\n", k,
                anees[k], 1e3 * std::sqrt(pos2[k]), 57.29578 * std::sqrt(rot2[k]));
  return c;
}

constexpr int kRuns = kSlowBuild ? 20 : 50;

template <typename Cfg>
void checkConsistent() {
  // 50 runs (20 in a slow build: the band widens with fewer runs, the
  // checks stay the same; support/slow_build.hpp).
  const Consistency c = monteCarlo<Cfg>(kRuns, 60);
  // A consistent filter's ANEES lies inside the band on ~95 % of frames
  // (frames are correlated, so allow 85 %), and its average sits in the band.
  CHECK(c.frac_inside >= 0.85);
  CHECK(c.mean_anees >= c.lo);
  CHECK(c.mean_anees <= c.hi);
  // Convergence from a poor prior (5 cm, 1.1 deg per axis) to the
  // map-limited accuracy: the errors at the last frame are well below.
  CHECK(c.rms_pos_last < 0.5 * c.rms_pos_first);
  CHECK(c.rms_rot_last < 0.5 * c.rms_rot_first);
}

}  // namespace

TEST_CASE("NEES of the camera pose stays in the 95% chi-square band (double)") {
  checkConsistent<ConfigD>();
}

TEST_CASE("NEES of the camera pose stays in the 95% chi-square band (float)") {
  checkConsistent<ConfigF>();
}

TEST_CASE("the NEES test catches an overconfident filter") {
  // The filter is told 0.4 px while the pixels carry 1 px: its covariance is
  // too small and the ANEES must leave the band upwards.
  const Consistency c = monteCarlo<ConfigD>(kRuns, 60, 0.4);
  CHECK(c.mean_anees > c.hi);
  CHECK(c.frac_inside < 0.5);
}
