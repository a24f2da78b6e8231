// The checkerboard as a start marker (checkerboard_marker.hpp) on boards
// painted into a synthetic view of the room through a known homography
// (anti-aliased by 4x4 samples a pixel): the inner corners against the
// homography's, at several turns and tilts, under blur and noise; boards
// cut by the image border, hidden in part, or of another size refused.
#include <doctest/doctest.h>

#include <Eigen/LU>

#include <cmath>
#include <cstdint>
#include <cstring>

#include <didslam/checkerboard_marker.hpp>
#include <didslam/rotation.hpp>
#include <didslam/sim/render.hpp>
#include <didslam/sim/synthetic_camera.hpp>

namespace {

using namespace didslam;
using didslam::sim::SyntheticCamera;
using didslam::sim::SyntheticCameraConfig;

constexpr int kW = 752, kH = 480;
std::uint8_t g_background[kW * kH];
std::uint8_t g_image[kW * kH];
std::uint8_t g_camera_buffer[kW * kH];
CheckerboardDetector<double> g_detector;
CheckerboardDetection<double> g_found;

// The room's right wall at 752x480 (texture, no marker) as the background.
void renderBackground() {
  SyntheticCameraConfig c;
  c.width = kW;
  c.height = kH;
  c.noise_sigma = 2.0;
  SyntheticCamera cam(c, g_camera_buffer, sizeof g_camera_buffer);
  REQUIRE(cam.open() == Status::kOk);
  Pose<double> T_WC;
  REQUIRE(cam.groundTruth(0, &T_WC) == Status::kOk);
  T_WC.q_WC = quatMultiply<double>(T_WC.q_WC, quatFromRotationVector<double>(Vec3<double>(0, 1.5708, 0), nullptr));
  const sim::Scene scene(c.seed, c.switches);
  sim::RenderOptions options;
  options.noise_sigma = 2.0f;
  REQUIRE(sim::renderImage(scene, scene.frameState(0, 0.0), cam.intrinsics(), T_WC,
                           MutableGreyImageView{g_background, kW, kH, kW}, options) == Status::kOk);
}

// A pinhole camera without distortion: the painted board's edges are
// straight in the image, as the detector's lines are in undistorted
// coordinates.
CameraModel<double> pinhole() {
  CameraIntrinsics<double> k;
  k.width = kW;
  k.height = kH;
  k.fx = k.fy = 500.0;
  k.cx = 0.5 * (kW - 1);
  k.cy = 0.5 * (kH - 1);
  CameraModel<double> model;
  REQUIRE(model.init(k) == Status::kOk);
  return model;
}

// The homography taking board points (u, v), in squares from the board's
// outer top-left corner, to pixels, from where the board's four outer
// corners (0,0), (nx,0), (nx,ny), (0,ny) are to appear.
Eigen::Matrix3d boardHomography(int nx, int ny, const Vec2<double> quad[4]) {
  const double u[4] = {0, double(nx), double(nx), 0}, v[4] = {0, 0, double(ny), double(ny)};
  Eigen::Matrix<double, 8, 8> A;
  Eigen::Matrix<double, 8, 1> b;
  for (int k = 0; k < 4; ++k) {
    A.row(2 * k) << u[k], v[k], 1, 0, 0, 0, -u[k] * quad[k].x(), -v[k] * quad[k].x();
    A.row(2 * k + 1) << 0, 0, 0, u[k], v[k], 1, -u[k] * quad[k].y(), -v[k] * quad[k].y();
    b(2 * k) = quad[k].x();
    b(2 * k + 1) = quad[k].y();
  }
  const Eigen::Matrix<double, 8, 1> h = A.partialPivLu().solve(b);
  Eigen::Matrix3d H;
  H << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0;
  return H;
}

Vec2<double> apply(const Eigen::Matrix3d& H, double u, double v) {
  const Eigen::Vector3d p = H * Eigen::Vector3d(u, v, 1.0);
  return Vec2<double>(p.x() / p.z(), p.y() / p.z());
}

// Paints an nx x ny board (its (0,0) square black) with a white margin of
// `margin` squares through H over the background into g_image, each pixel
// the mean of 4x4 samples. `hide`: squares (i, j) painted grey instead.
void paintBoard(int nx, int ny, const Eigen::Matrix3d& H, double margin = 0.6, int hide_i = -1, int hide_j = -1) {
  std::memcpy(g_image, g_background, sizeof g_image);
  const Eigen::Matrix3d Hinv = H.inverse();
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      double sum = 0.0;
      bool touched = false;
      for (int sy = 0; sy < 4; ++sy) {
        for (int sx = 0; sx < 4; ++sx) {
          const Vec2<double> uv = apply(Hinv, x - 0.375 + 0.25 * sx, y - 0.375 + 0.25 * sy);
          double g = g_background[y * kW + x];
          if (uv.x() >= -margin && uv.y() >= -margin && uv.x() < nx + margin && uv.y() < ny + margin) {
            touched = true;
            g = 235.0;
            if (uv.x() >= 0 && uv.y() >= 0 && uv.x() < nx && uv.y() < ny) {
              const int i = int(std::floor(uv.x())), j = int(std::floor(uv.y()));
              g = (i + j) % 2 == 0 ? 20.0 : 235.0;
              if (i == hide_i && j == hide_j) g = 128.0;
            }
          }
          sum += g;
        }
      }
      if (touched) g_image[y * kW + x] = static_cast<std::uint8_t>(std::lround(sum / 16.0));
    }
  }
}

// The detection's worst inner corner against the homography's.
double worstCorner(const CheckerboardDetection<double>& d, const Eigen::Matrix3d& H) {
  double worst = 0.0;
  for (int j = 0; j < d.inner_y; ++j)
    for (int i = 0; i < d.inner_x; ++i)
      worst = std::fmax(worst, (d.at(i, j) - apply(H, i + 1.0, j + 1.0)).norm());
  return worst;
}

GreyImageView image() { return GreyImageView{g_image, kW, kH, kW}; }

// The board's outer corners in the image for a turn (0..3 quarter turns
// clockwise on screen), a width in pixels (four fifths of it when turned a
// quarter, to stay in the frame) and a tilt (its far side narrower).
void placeBoard(int turn, double width_px, double tilt, Vec2<double> quad[4]) {
  const double w = turn % 2 == 1 ? 0.8 * width_px : width_px;
  const double hw = 0.5 * w, hh = 0.35 * w;
  const Vec2<double> q[4] = {{-hw * (1 - tilt), -hh}, {hw * (1 - tilt), -hh}, {hw, hh}, {-hw, hh}};
  for (int k = 0; k < 4; ++k) {
    Vec2<double> p = q[k];
    for (int t = 0; t < turn; ++t) p = Vec2<double>(-p.y(), p.x());  // a quarter turn clockwise on screen
    quad[k] = Vec2<double>(376.0, 240.0) + p;
  }
}

}  // namespace

TEST_CASE("a painted board is found whole, its inner corners within 0.5 px, named from the black corner") {
  renderBackground();
  REQUIRE(g_detector.init(pinhole(), CheckerboardParams{}) == Status::kOk);
  double worst_all = 0.0;
  int cases = 0;
  for (int turn = 0; turn < 4; ++turn) {
    for (const double tilt : {0.0, 0.25}) {
      for (const double width : {420.0, 560.0}) {
        CAPTURE(turn);
        CAPTURE(tilt);
        CAPTURE(width);
        Vec2<double> quad[4];
        placeBoard(turn, width, tilt, quad);
        const Eigen::Matrix3d H = boardHomography(10, 7, quad);
        paintBoard(10, 7, H);
        const Status st = g_detector.detect(image(), &g_found);
        REQUIRE(st == Status::kOk);
        CHECK(g_found.inner_x == 9);
        CHECK(g_found.inner_y == 6);
        const double worst = worstCorner(g_found, H);
        CHECK(worst < 0.5);
        worst_all = std::fmax(worst_all, worst);
        ++cases;
      }
    }
  }
  MESSAGE(cases << " boards (4 turns, 2 tilts, 2 sizes): worst inner corner " << worst_all << " px");
}

TEST_CASE("under blur and noise the board's corners stay within 0.5 px") {
  renderBackground();
  REQUIRE(g_detector.init(pinhole(), CheckerboardParams{}) == Status::kOk);
  Vec2<double> quad[4];
  placeBoard(0, 480.0, 0.15, quad);
  const Eigen::Matrix3d H = boardHomography(10, 7, quad);
  for (const int passes : {1, 3}) {
    for (const int noise : {0, 6}) {
      CAPTURE(passes);
      CAPTURE(noise);
      paintBoard(10, 7, H);
      static std::uint8_t copy[kW * kH];
      for (int p = 0; p < passes; ++p) {  // a 3x3 box blur
        std::memcpy(copy, g_image, sizeof copy);
        for (int y = 1; y + 1 < kH; ++y)
          for (int x = 1; x + 1 < kW; ++x) {
            int s = 0;
            for (int dy = -1; dy <= 1; ++dy)
              for (int dx = -1; dx <= 1; ++dx) s += copy[(y + dy) * kW + x + dx];
            g_image[y * kW + x] = static_cast<std::uint8_t>((s + 4) / 9);
          }
      }
      std::uint32_t state = 12345u;  // a seeded uniform noise of +-noise grey levels
      for (int i = 0; i < kW * kH && noise > 0; ++i) {
        state = state * 1664525u + 1013904223u;
        const int n = int(state >> 24) % (2 * noise + 1) - noise;
        const int g = g_image[i] + n;
        g_image[i] = static_cast<std::uint8_t>(g < 0 ? 0 : (g > 255 ? 255 : g));
      }
      REQUIRE(g_detector.detect(image(), &g_found) == Status::kOk);
      CHECK(worstCorner(g_found, H) < 0.5);
    }
  }
}

TEST_CASE("a board cut by the border, with a square hidden, or of another size is refused") {
  renderBackground();
  REQUIRE(g_detector.init(pinhole(), CheckerboardParams{}) == Status::kOk);
  Vec2<double> quad[4];
  placeBoard(0, 480.0, 0.0, quad);
  {
    Vec2<double> shifted[4];
    for (int k = 0; k < 4; ++k) shifted[k] = quad[k] + Vec2<double>(180.0, 0.0);  // its right end out of view
    paintBoard(10, 7, boardHomography(10, 7, shifted));
    CHECK(g_detector.detect(image(), &g_found) == Status::kNotFound);
  }
  paintBoard(10, 7, boardHomography(10, 7, quad), 0.6, 4, 2);  // one black square grey
  CHECK(g_detector.detect(image(), &g_found) == Status::kNotFound);
  paintBoard(9, 7, boardHomography(9, 7, quad));  // 9 x 7: both odd, not the board looked for
  CHECK(g_detector.detect(image(), &g_found) == Status::kNotFound);
  paintBoard(10, 7, boardHomography(10, 7, quad));  // the control: the same view, whole
  CHECK(g_detector.detect(image(), &g_found) == Status::kOk);
  CHECK(g_detector.largestSet() == 35);
}

TEST_CASE("the board detector refuses a board both of whose sides are even or odd, and bad calls") {
  CheckerboardDetector<double> detector;
  CheckerboardParams p;
  p.squares_x = 8;
  p.squares_y = 6;
  CHECK(detector.init(pinhole(), p) == Status::kInvalidArgument);
  p.squares_x = 9;
  p.squares_y = 7;
  CHECK(detector.init(pinhole(), p) == Status::kInvalidArgument);
  p.squares_x = 17;
  p.squares_y = 8;
  CHECK(detector.init(pinhole(), p) == Status::kInvalidArgument);
  CHECK(detector.detect(image(), &g_found) == Status::kBadState);
  REQUIRE(detector.init(pinhole(), CheckerboardParams{}) == Status::kOk);
  CHECK(detector.detect(image(), nullptr) == Status::kInvalidArgument);
  CHECK(detector.detect(GreyImageView{g_image, kW - 1, kH, kW}, &g_found) == Status::kBadData);
  ReferencePoint<double> refs[4];
  CheckerboardDetection<double> empty;
  CHECK(checkerboardReferencePoints(empty, 0.04, refs) == Status::kInvalidArgument);
}

TEST_CASE("the board's reference points are its outermost inner corners, in its own frame") {
  renderBackground();
  REQUIRE(g_detector.init(pinhole(), CheckerboardParams{}) == Status::kOk);
  Vec2<double> quad[4];
  placeBoard(0, 480.0, 0.1, quad);
  const Eigen::Matrix3d H = boardHomography(10, 7, quad);
  paintBoard(10, 7, H);
  REQUIRE(g_detector.detect(image(), &g_found) == Status::kOk);
  ReferencePoint<double> refs[4];
  REQUIRE(checkerboardReferencePoints(g_found, 0.04, refs) == Status::kOk);
  const double X[4] = {0.0, 0.32, 0.32, 0.0}, Y[4] = {0.0, 0.0, 0.2, 0.2};
  const int I[4] = {1, 9, 9, 1}, J[4] = {1, 1, 6, 6};
  for (int k = 0; k < 4; ++k) {
    CHECK((refs[k].X_W - Vec3<double>(X[k], Y[k], 0.0)).norm() < 1e-12);
    CHECK((refs[k].uv - apply(H, I[k], J[k])).norm() < 0.5);
  }
}

TEST_CASE("a board with an odd number of squares along x, and a stray square beside a board") {
  renderBackground();
  SUBCASE("7 x 10 squares, upright") {
    CheckerboardParams p;
    p.squares_x = 7;
    p.squares_y = 10;
    REQUIRE(g_detector.init(pinhole(), p) == Status::kOk);
    const Vec2<double> quad[4] = {{246, 40}, {506, 44}, {516, 440}, {236, 436}};
    const Eigen::Matrix3d H = boardHomography(7, 10, quad);
    paintBoard(7, 10, H);
    REQUIRE(g_detector.detect(image(), &g_found) == Status::kOk);
    CHECK(g_found.inner_x == 6);
    CHECK(g_found.inner_y == 9);
    CHECK(worstCorner(g_found, H) < 0.5);
  }
  SUBCASE("a lone black square painted in the room beside a 10 x 7 board is not taken for part of it") {
    REQUIRE(g_detector.init(pinhole(), CheckerboardParams{}) == Status::kOk);
    Vec2<double> quad[4];
    placeBoard(0, 420.0, 0.0, quad);
    const Eigen::Matrix3d H = boardHomography(10, 7, quad);
    paintBoard(10, 7, H);
    for (int y = 20; y < 100; ++y)  // a white card with a black square, above the board's right end
      for (int x = 600; x < 700; ++x)
        g_image[y * kW + x] = (x >= 630 && x < 670 && y >= 40 && y < 80) ? 20 : 235;
    REQUIRE(g_detector.detect(image(), &g_found) == Status::kOk);
    CHECK(g_detector.largestSet() == 35);
    CHECK(worstCorner(g_found, H) < 0.5);
  }
}
