// The metric start on real data: the four board corners of frame 1 of
// vamr_checkerboard (reference_points.txt, SPEC §9 format), through its
// calibration (k1 = -0.30), against the frame-0 ground truth of
// groundtruth.txt. Skips with a message when the data folder is absent (it
// is not part of the repository).
#include <didslam/pnp.hpp>
#include <doctest/doctest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "pnp/pnp_test_util.hpp"

using namespace didslam;
using namespace didslam::test;

namespace {

#ifndef DIDSLAM_VAMR_DATA_DIR
#define DIDSLAM_VAMR_DATA_DIR ""
#endif

const std::string kDataDir = DIDSLAM_VAMR_DATA_DIR;

// The non-empty, non-comment lines of a file ('#' starts a comment).
bool readDataLines(const std::string& path, std::string* lines, int max_lines, int* count) {
  std::ifstream in(path);
  if (!in) return false;
  *count = 0;
  std::string line;
  while (std::getline(in, line) && *count < max_lines) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    lines[(*count)++] = line;
  }
  return true;
}

}  // namespace

TEST_CASE("PnP from the four board corners matches the ground truth of frame 0") {
  const std::string calib_path = kDataDir + "/calibration.txt";
  if (kDataDir.empty() || !std::ifstream(calib_path)) {
    MESSAGE("SKIPPED: vamr_checkerboard data not found at '", kDataDir,
            "' (configure with -DDIDSLAM_VAMR_DATA_DIR=<folder> to run this test)");
    return;
  }
  std::string lines[kPnPMaxPoints];
  int count = 0;

  REQUIRE(readDataLines(calib_path, lines, 1, &count));
  REQUIRE(count == 1);
  CameraIntrinsics<double> k;
  {
    std::istringstream ss(lines[0]);
    ss >> k.width >> k.height >> k.fx >> k.fy >> k.cx >> k.cy >> k.k1 >> k.k2 >> k.p1 >> k.p2 >>
        k.k3;
    REQUIRE(!ss.fail());
  }
  CameraModel<double> cam;
  REQUIRE(cam.init(k) == Status::kOk);

  REQUIRE(readDataLines(kDataDir + "/reference_points.txt", lines, kPnPMaxPoints, &count));
  REQUIRE(count >= kPnPMinPoints);
  ReferencePoint<double> points[kPnPMaxPoints];
  const int n = count;
  for (int j = 0; j < n; ++j) {
    std::istringstream ss(lines[j]);
    ss >> points[j].X_W(0) >> points[j].X_W(1) >> points[j].X_W(2) >> points[j].uv(0) >>
        points[j].uv(1);
    REQUIRE(!ss.fail());
  }

  REQUIRE(readDataLines(kDataDir + "/groundtruth.txt", lines, 1, &count));
  REQUIRE(count == 1);
  Scene truth;
  {
    std::istringstream ss(lines[0]);
    double t, qx, qy, qz, qw;
    ss >> t >> truth.T_WC.r_WC(0) >> truth.T_WC.r_WC(1) >> truth.T_WC.r_WC(2) >> qx >> qy >> qz >>
        qw;
    REQUIRE(!ss.fail());
    truth.T_WC.q_WC = Quat<double>(qw, qx, qy, qz).normalized();  // TUM order is x y z w
  }
  truth.n = n;
  for (int j = 0; j < n; ++j) truth.points[j] = points[j];

  PnPResult<double> res;
  REQUIRE(solvePnP(cam, points, n, PnPParams<double>{}, &res) == Status::kOk);
  const double pos_err = (res.T_WC.r_WC - truth.T_WC.r_WC).norm();
  const double rot_err = rotationError(res.T_WC.q_WC, truth.T_WC.q_WC);
  // The ground truth's own reprojection of the corners.
  const Mat3<double> R_WC = rotationMatrix(truth.T_WC.q_WC);
  double gt_sq = 0;
  for (int j = 0; j < n; ++j) {
    Vec2<double> uv;
    REQUIRE(cam.project(R_WC.transpose() * (points[j].X_W - truth.T_WC.r_WC), uv, nullptr) ==
            Status::kOk);
    gt_sq += (uv - points[j].uv).squaredNorm();
  }
  const double gt_rms = std::sqrt(gt_sq / n);
  const double d2 = mahalanobis2(cam, truth, res.T_WC, 1.0);
  MESSAGE("vamr frame 0, ", n, " corners: |dr| ", pos_err, " m, angle ", rot_err,
          " rad, rms ", res.rms_px, " px (ground truth reprojects at ", gt_rms,
          " px), planar ", res.planar, ", iterations ", res.iterations,
          ", d2 at 1 px ", d2);
  CHECK(res.planar);
  // Bound. The corners' pixels and the ground truth (a PnP on all 54 inner
  // corners of the course data) each carry sub-pixel error; with 4 points
  // there are 8 - 6 = 2 residual degrees of freedom, so the residual says
  // little, and the pose error is judged against the first-order covariance
  // sigma^2 (J^T J)^-1 at sigma = 1 px (a generous corner accuracy): d2 must
  // be below the chi-square(6) 1e-4 quantile, 27.86. In metres that
  // covariance gives ~2-3 mm at this 0.4 m range, so the absolute check is
  // 1 cm and 1 degree — what the engine needs of a metric start.
  CHECK(d2 <= 27.86);
  CHECK(pos_err <= 0.01);
  CHECK(rot_err <= M_PI / 180.0);
  CHECK(res.rms_px <= 1.0);
}
