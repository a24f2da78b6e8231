// solvePnP on seeded random poses and point sets, planar and non-planar,
// n = 4, 5, 6, 10, 20, through the real data's distorted camera: exact with
// exact pixels; with pixel noise, errors consistent with the first-order
// covariance sigma^2 (J^T J)^-1 and an RMS at the noise level.
#include <didslam/pnp.hpp>
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "pnp/pnp_test_util.hpp"

using namespace didslam;
using namespace didslam::test;

namespace {

constexpr int kSizes[] = {4, 5, 6, 10, 20};
constexpr Layout kLayouts[] = {Layout::kPlanar, Layout::kNonPlanar};

const char* name(Layout l) { return l == Layout::kPlanar ? "planar" : "non-planar"; }

// Noise-free bounds. Double: the refinement stops at a step of 1e-10 (rad,
// m per m of depth) and the camera inverts the distortion to 1e-6 px; at
// f = 420 px and 0.35-0.8 m that is ~1e-9 m, so 1e-6 m / 1e-6 rad leaves
// three orders for conditioning (n = 4). Float: pixels are rounded to
// ~3e-5 px at u ~ 700 and the distortion inverted to 1e-3 px, ~2e-6 rad per
// point; the poorest geometry (4 points, 0.8 m) amplifies that by ~1e2.
template <typename S> struct ExactBound;
template <> struct ExactBound<double> { static constexpr double kPos = 1e-6, kRot = 1e-6; };
template <> struct ExactBound<float> { static constexpr double kPos = 1e-3, kRot = 1e-3; };

}  // namespace

TEST_CASE_TEMPLATE("noise-free pixels give the exact pose", S, float, double) {
  const CameraModel<double> cam_d = vamrCamera<double>();
  const CameraModel<S> cam = vamrCamera<S>();
  std::mt19937 rng(20240604u);
  constexpr int kTrials = 20;
  for (Layout layout : kLayouts) {
    for (int n : kSizes) {
      double max_pos = 0, max_rot = 0, max_rms = 0;
      int max_it = 0, ok_count = 0, planar_flag = 0;
      for (int t = 0; t < kTrials; ++t) {
        const Scene s = makeScene(rng, layout, n, 0.0, cam_d);
        ReferencePoint<S> pts[kPnPMaxPoints];
        castPoints(s, pts);
        PnPResult<S> res;
        const Status st = solvePnP(cam, pts, n, PnPParams<S>{}, &res);
        if (st != Status::kOk) {
          MESSAGE(std::string(name(layout)), " n=", n, " trial ", t, ": ", std::string(toString(st)));
          continue;
        }
        ++ok_count;
        planar_flag += res.planar ? 1 : 0;
        const Pose<double> e = toDouble(res.T_WC);
        max_pos = std::max(max_pos, (e.r_WC - s.T_WC.r_WC).norm());
        max_rot = std::max(max_rot, rotationError(e.q_WC, s.T_WC.q_WC));
        max_rms = std::max(max_rms, double(res.rms_px));
        max_it = std::max(max_it, res.iterations);
      }
      CAPTURE(n);
      CAPTURE(name(layout));
      MESSAGE((std::string(sizeof(S) == 4 ? "float " : "double ") + name(layout)), " n=", n,
              ": max |dr| ", max_pos, " m, max angle ", max_rot, " rad, max rms ", max_rms,
              " px, max iterations ", max_it);
      // Known weakness: at n = 4 a few sets are refused (kDegenerate: float
      // planar, the refinement's conditioning test at 10 eps; non-planar,
      // no start in the basin). A refusal is allowed there, never a wrong
      // kOk: every pose returned meets the bounds below.
      // In float, refusals by the same conditioning test also occur beyond
      // n = 4 on ARM (fused multiply-adds round differently: 1 of 20 at
      // planar n = 6 on armhf), so float allows one there.
      const int min_ok = n == 4 ? kTrials * 3 / 4 : (sizeof(S) == 4 ? kTrials - 1 : kTrials);
      CHECK(ok_count >= min_ok);
      // A 4-point "non-planar" set can fall under the 1 % thickness test
      // (which flips with rounding across processors): allow one there.
      if (layout == Layout::kPlanar)
        CHECK(planar_flag == ok_count);
      else
        CHECK(planar_flag <= (n == 4 ? 1 : 0));
      CHECK(max_pos <= ExactBound<S>::kPos);
      CHECK(max_rot <= ExactBound<S>::kRot);
    }
  }
}

// With pixel noise N(0, sigma^2) per coordinate the least-squares pose error
// delta is, to first order, N(0, sigma^2 (J^T J)^-1) (the Cramér–Rao bound,
// which Gauss–Newton attains), so d2 = delta^T (J^T J / sigma^2) delta is
// chi-square with 6 degrees of freedom: mean 6, P(d2 > 16.81) = 1 %.
// What can be asserted, and is:
// - the solver never returns a worse minimum than the one around the truth
//   (the refinement started at the true pose): rms <= rms_truth_basin;
// - when it returns that minimum (the usual case), d2 follows chi-square(6)
//   for n >= 6: mean 6 +- 25 %, at most 3 % above the 1 % quantile;
//   at n = 4-5 the first-order covariance is not valid (flat, curved cost)
//   and d2 is only reported;
// - when it returns a different, lower minimum, the data are ambiguous (the
//   planar two-fold ambiguity: the maximum-likelihood pose is the wrong one,
//   which no solver can undo); such trials are counted and must stay rare;
// - the RMS is the noise level: E[n rms^2] = (2n - 6) sigma^2, so the mean
//   of n rms^2 / ((2n - 6) sigma^2) over the trials is 1 +- 10 % (standard
//   error ~3 % here);
// - the metres and radians are reported, not bounded by a fixed number: with
//   random points (sometimes clustered) at up to 0.8 m the covariance ranges
//   over orders of magnitude, and d2 is the bound derived for each trial.
// - a measured weakness, bounded: the solver sometimes ends in a worse local
//   minimum than the truth's (all its starts outside that basin), at most
//   2 % of the trials.
// Known weakness, counted and bounded: n = 4 with noise (mostly non-planar),
// where the EPnP linearisations and the planar-style start can all miss the
// basin and solvePnP refuses with kDegenerate or kNotConverged (never kOk).
TEST_CASE("noisy pixels: pose error consistent with the covariance, RMS at the noise level") {
  const CameraModel<double> cam = vamrCamera<double>();
  std::mt19937 rng(777u);
  constexpr int kTrials = 50;
  for (double sigma : {0.5, 1.0}) {
    int total = 0, stats_n = 0, mean_n = 0, above_1pct = 0, ambiguous = 0, failures = 0, failures_n4 = 0,
        worse = 0;
    double sum_d2 = 0, sum_rms_ratio = 0, max_pos = 0, max_rot = 0;
    for (Layout layout : kLayouts) {
      for (int n : kSizes) {
        double sum_rms = 0, max_d2_here = 0, max_pos_here = 0;
        int ok_here = 0;
        for (int t = 0; t < kTrials; ++t) {
          const Scene s = makeScene(rng, layout, n, sigma, cam);
          PnPResult<double> res;
          const Status st = solvePnP(cam, s.points, n, PnPParams<double>{}, &res);
          if (st != Status::kOk) {
            const bool known = n == 4;
            (known ? failures_n4 : failures) += 1;
            if (!known)
              MESSAGE(std::string(name(layout)), " n=", n, " sigma=", sigma, ": ",
                      std::string(toString(st)));
            continue;
          }
          ++total;
          ++ok_here;
          pnp::PoseCW<double> basin = toPoseCW(s.T_WC);
          double rms_basin = 0;
          int it = 0;
          REQUIRE(pnp::refinePose(cam, s.points, n, 500, &basin, &rms_basin, &it) == Status::kOk);
          if (res.rms_px > rms_basin + 1e-9) ++worse;
          sum_rms_ratio += n * double(res.rms_px) * res.rms_px / ((2.0 * n - 6.0) * sigma * sigma);
          sum_rms += res.rms_px;
          const double d2 = mahalanobis2(cam, s, res.T_WC, sigma);
          max_d2_here = std::max(max_d2_here, d2);
          if (res.rms_px < rms_basin - 1e-9) {
            ++ambiguous;  // a lower minimum than the truth's
            continue;
          }
          const double pos = (res.T_WC.r_WC - s.T_WC.r_WC).norm();
          max_pos_here = std::max(max_pos_here, pos);
          if (n >= 6) {
            ++stats_n;
            // The mean is taken below chi2(6)'s 0.1 % tail (22.46): one trial
            // in a far minimum (seen on aarch64, where FMA rounding moves
            // which trial lands there) would otherwise dominate it. The tail
            // itself is bounded by above_1pct.
            if (d2 <= 22.46) {
              sum_d2 += d2;
              ++mean_n;
            }
            if (d2 > 16.81) ++above_1pct;
          }
          if (n >= 10) {
            max_pos = std::max(max_pos, pos);
            max_rot = std::max(max_rot, rotationError(res.T_WC.q_WC, s.T_WC.q_WC));
          }
        }
        MESSAGE("sigma ", sigma, " px, ", std::string(name(layout)), " n=", n, ": ", ok_here,
                "/", kTrials, " ok, max |dr| (truth's minimum) ", max_pos_here,
                " m, max d2 ", max_d2_here, ", mean rms ", sum_rms / std::max(1, ok_here), " px");
      }
    }
    const double mean_d2 = sum_d2 / std::max(1, mean_n);
    const double rms_ratio = sum_rms_ratio / total;
    MESSAGE("sigma ", sigma, " px: ", total, " solved, mean d2 (n >= 6) ", mean_d2,
            " (6), above the 1% quantile ", above_1pct, "/", stats_n, ", ambiguous ", ambiguous,
            ", worse than the truth's minimum ", worse, ", mean n rms^2/((2n-6) sigma^2) ",
            rms_ratio, ", n >= 10: max |dr| ", max_pos, " m, max angle ", max_rot,
            " rad; refused at n=4: ", failures_n4, "/", 2 * kTrials);
    CAPTURE(sigma);
    CHECK(failures == 0);
    CHECK(failures_n4 <= 2 * kTrials / 4);
    CHECK(worse <= 0.02 * total);
    CHECK(ambiguous <= 0.03 * total);
    CHECK(mean_d2 == doctest::Approx(6.0).epsilon(0.25));
    CHECK(above_1pct <= 0.03 * stats_n);
    CHECK(rms_ratio == doctest::Approx(1.0).epsilon(0.1));
  }
}

TEST_CASE("float agrees with double on noisy pixels") {
  // The float instantiation solves the same problems; its difference from
  // the double solution is rounding, far below the noise-induced error.
  const CameraModel<double> cam_d = vamrCamera<double>();
  const CameraModel<float> cam_f = vamrCamera<float>();
  std::mt19937 rng(99u);
  double max_pos = 0, max_rot = 0;
  int mismatches = 0;
  for (Layout layout : kLayouts) {
    for (int n : kSizes) {
      for (int t = 0; t < 10; ++t) {
        const Scene s = makeScene(rng, layout, n, 1.0, cam_d);
        ReferencePoint<float> pts[kPnPMaxPoints];
        castPoints(s, pts);
        PnPResult<double> rd;
        PnPResult<float> rf;
        const Status sd = solvePnP(cam_d, s.points, n, PnPParams<double>{}, &rd);
        const Status sf = solvePnP(cam_f, pts, n, PnPParams<float>{}, &rf);
        if (sd != sf) ++mismatches;
        if (sd != Status::kOk || sf != Status::kOk) continue;  // the known n = 4 refusals
        // Two nearly equal minima (the planar ambiguity) may be resolved
        // differently by rounding; compare only where both agree on it.
        if (std::fabs(double(rf.rms_px) - rd.rms_px) > 1e-3) continue;
        const Pose<double> ef = toDouble(rf.T_WC);
        max_pos = std::max(max_pos, (ef.r_WC - rd.T_WC.r_WC).norm());
        max_rot = std::max(max_rot, rotationError(ef.q_WC, rd.T_WC.q_WC));
      }
    }
  }
  MESSAGE("float vs double at 1 px noise: max |dr| ", max_pos, " m, max angle ", max_rot,
          " rad, status differs in ", mismatches, "/100");
  // Float rounding (~1e-7 relative, distortion inverted to 1e-3 px) is
  // amplified by up to ~1e3 along the flat directions of 4-5 point sets.
  CHECK(mismatches <= 3);
  CHECK(max_pos <= 2e-3);
  CHECK(max_rot <= 2e-3);
}

TEST_CASE("the same input gives bit-identical output") {
  const CameraModel<double> cam = vamrCamera<double>();
  std::mt19937 rng(5u);
  for (Layout layout : kLayouts) {
    const Scene s = makeScene(rng, layout, 10, 1.0, cam);
    PnPResult<double> a, b;
    REQUIRE(solvePnP(cam, s.points, s.n, PnPParams<double>{}, &a) == Status::kOk);
    REQUIRE(solvePnP(cam, s.points, s.n, PnPParams<double>{}, &b) == Status::kOk);
    CHECK((a.T_WC.r_WC.array() == b.T_WC.r_WC.array()).all());
    CHECK((a.T_WC.q_WC.array() == b.T_WC.q_WC.array()).all());
    CHECK(a.rms_px == b.rms_px);
    CHECK(a.iterations == b.iterations);
  }
}
