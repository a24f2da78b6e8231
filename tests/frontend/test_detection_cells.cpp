// Which cells a detection scans (detection_cells.hpp): the motion field
// against a point moved and re-projected (an independent reference), the
// dwell time on hand-worked cases, and the selection's budget, order and
// behaviour at rest.
#include <didslam/detection_cells.hpp>
#include <doctest/doctest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

using namespace didslam;

namespace {

CameraIntrinsics<double> pinhole() {
  CameraIntrinsics<double> k;
  k.width = 640;
  k.height = 480;
  k.fx = 520.0;
  k.fy = 515.0;
  k.cx = 318.0;
  k.cy = 250.0;
  return k;
}

// Pixel of camera-frame point p under the pinhole of k.
Vec2<double> pixelOf(const CameraIntrinsics<double>& k, const Vec3<double>& p) {
  return Vec2<double>(k.fx * p(0) / p(2) + k.cx, k.fy * p(1) / p(2) + k.cy);
}

}  // namespace

TEST_CASE("the motion field is the pixel velocity of a static point seen by the moving camera") {
  const CameraIntrinsics<double> k = pinhole();
  const Vec3<double> t_C(0.3, -0.2, 0.5), w_C(0.4, -1.1, 0.7);
  const double h = 1e-6;
  for (double u : {20.0, 318.0, 600.0})
    for (double v : {15.0, 250.0, 470.0})
      for (double z : {0.8, 3.0, 1e6}) {
        // The point at depth z on pixel (u, v); the camera moves by t_C h
        // and turns by w_C h (R = exp([w_C h]x)), so the point, in the new
        // camera frame, is R^T (p - t_C h).
        const Vec3<double> p((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z);
        const Vec3<double> a = w_C * h;
        const double th = a.norm();
        const Vec3<double> ax = a / th;
        const Eigen::Matrix3d R = Eigen::AngleAxisd(th, ax).toRotationMatrix();
        const Vec3<double> p1 = R.transpose() * (p - t_C * h);
        const Vec3<double> p0 = R * (p + t_C * h);  // the camera moved back by h
        const Vec2<double> ref = (pixelOf(k, p1) - pixelOf(k, p0)) / (2 * h);
        const Vec2<double> f = motionField(k, t_C, w_C, 1.0 / z, u, v);
        CHECK((f - ref).norm() < 1e-5 * (1.0 + ref.norm()));
      }
}

TEST_CASE("the dwell time is the time the flow takes to reach the margin") {
  const CameraIntrinsics<double> k = pinhole();  // x in [m, 639 - m], y in [m, 479 - m]
  const double m = 7.0, cap = 2.0;
  // 100 px/s to the right from x = 439: 200 - 7 = 193 px of room.
  CHECK(dwellTime(k, Vec2<double>(100, 0), 439.0, 240.0, m, cap) == doctest::Approx(1.93));
  // Up and left: the nearer of the two edges in time.
  CHECK(dwellTime(k, Vec2<double>(-50, -300), 300.0, 200.0, m, cap) ==
        doctest::Approx((200.0 - m) / 300.0));
  // No flow, or a slow one: the cap.
  CHECK(dwellTime(k, Vec2<double>(0, 0), 300.0, 200.0, m, cap) == cap);
  CHECK(dwellTime(k, Vec2<double>(1, 1), 300.0, 200.0, m, cap) == cap);
  // Already at the margin: 0.
  CHECK(dwellTime(k, Vec2<double>(0, 0), 3.0, 200.0, m, cap) == 0.0);
  CHECK(dwellTime(k, Vec2<double>(0, 0), 300.0, 475.0, m, cap) == 0.0);
}

TEST_CASE("detection scans the free cells the motion keeps in view longest, within its budget") {
  const CameraIntrinsics<double> k = pinhole();
  DetectionCellsInput<double> in;
  in.intrinsics = &k;
  in.rho = 0.5;
  in.cell_px = 32;
  in.cols = 20;
  in.rows = 15;
  in.margin_px = 7.0;
  const int cells = in.cols * in.rows;
  auto freeCells = [&](const std::vector<std::uint8_t>& occ) {
    std::vector<int> out;
    for (int i = 0; i < cells; ++i)
      if (occ[i] == 0) out.push_back(i);
    return out;
  };

  SUBCASE("at rest: the first free cells in raster order from start_cell, as before") {
    std::vector<std::uint8_t> occ(cells, 0);
    occ[45] = occ[46] = 1;
    REQUIRE(selectDetectionCells(in, 64, 40, occ.data()) == Status::kOk);
    const std::vector<int> kept = freeCells(occ);
    REQUIRE(kept.size() == 64u);
    // Cells 40..105 less the two taken ones.
    std::vector<int> want;
    for (int i = 40; i < 106; ++i)
      if (i != 45 && i != 46) want.push_back(i);
    CHECK(kept == want);
    CHECK(occ[45] != 0);
  }

  SUBCASE("tilting up (the scene enters at the top): the top rows") {
    in.w_C = Vec3<double>(1.2, 0, 0);  // the optical axis turns towards -y: content moves down
    const Vec2<double> f = motionField(k, in.t_C, in.w_C, in.rho, 318.0, 250.0);
    REQUIRE(f(1) > 100.0);
    std::vector<std::uint8_t> occ(cells, 0);
    REQUIRE(selectDetectionCells(in, 40, 123, occ.data()) == Status::kOk);
    const std::vector<int> kept = freeCells(occ);
    REQUIRE(kept.size() == 40u);
    for (int c : kept) CHECK(c / in.cols <= 2);  // 40 cells: the first two rows and some of the third
  }

  SUBCASE("a budget larger than the free cells keeps them all; 0 keeps none") {
    in.w_C = Vec3<double>(0.3, 0.9, -0.2);
    std::vector<std::uint8_t> occ(cells, 1);
    for (int i = 0; i < cells; i += 7) occ[i] = 0;
    const std::vector<int> before = freeCells(occ);
    std::vector<std::uint8_t> all = occ;
    REQUIRE(selectDetectionCells(in, cells, 0, all.data()) == Status::kOk);
    CHECK(freeCells(all) == before);
    REQUIRE(selectDetectionCells(in, 0, 0, occ.data()) == Status::kOk);
    CHECK(freeCells(occ).empty());
  }

  SUBCASE("bad input: refused, the cells untouched") {
    std::vector<std::uint8_t> occ(cells, 0);
    occ[3] = 1;
    const std::vector<std::uint8_t> before = occ;
    CHECK(selectDetectionCells(in, -1, 0, occ.data()) == Status::kInvalidArgument);
    CHECK(selectDetectionCells(in, 4, 0, static_cast<std::uint8_t*>(nullptr)) ==
          Status::kInvalidArgument);
    DetectionCellsInput<double> bad = in;
    bad.intrinsics = nullptr;
    CHECK(selectDetectionCells(bad, 4, 0, occ.data()) == Status::kInvalidArgument);
    bad = in;
    bad.cell_px = 0;
    CHECK(selectDetectionCells(bad, 4, 0, occ.data()) == Status::kInvalidArgument);
    CHECK(occ == before);
  }

  SUBCASE("a NaN motion ranks every cell alike: the raster order again") {
    in.w_C = Vec3<double>(std::numeric_limits<double>::quiet_NaN(), 0, 0);
    std::vector<std::uint8_t> occ(cells, 0);
    REQUIRE(selectDetectionCells(in, 10, 290, occ.data()) == Status::kOk);
    const std::vector<int> kept = freeCells(occ);
    CHECK(kept == std::vector<int>{290, 291, 292, 293, 294, 295, 296, 297, 298, 299});
  }
}
