// The start marker's detector (square_marker.hpp) on the synthetic camera's
// marker: its corners against the exact projections of the scene's marker
// corners, under noise, blur, perspective and occlusion (each either within
// 0.5 px or refused), and no marker where there is none.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <didslam/rotation.hpp>
#include <didslam/sim/render.hpp>
#include <didslam/sim/scene.hpp>
#include <didslam/sim/synthetic_camera.hpp>
#include <didslam/square_marker.hpp>

#include "sim_test_support.hpp"

namespace {

using namespace didslam;
using didslam::sim::SyntheticCamera;
using didslam::sim::SyntheticCameraConfig;

std::uint8_t g_frame[752 * 480];
std::uint8_t g_scratch[752 * 480];

// Frame `index` of a synthetic run, rendered as the camera would render it
// (scene state, ground-truth pose, sensor noise) into g_frame.
// With a `yaw_rad`, the camera is turned by it about its own y axis.
bool renderFrame(const SyntheticCameraConfig& config, int index, GreyImageView* image, double yaw_rad = 0.0) {
  SyntheticCamera cam(config, g_scratch, sizeof g_scratch);
  if (cam.open() != Status::kOk) return false;
  Pose<double> T_WC;
  if (cam.groundTruth(index, &T_WC) != Status::kOk) return false;
  T_WC.q_WC = quatMultiply<double>(T_WC.q_WC, quatFromRotationVector<double>(Vec3<double>(0, yaw_rad, 0), nullptr));
  const sim::Scene scene(config.seed, config.switches);
  const sim::SceneFrame state =
      scene.frameState(static_cast<std::uint32_t>(index), double(cam.frameTime(index)) * 1e-9);
  const MutableGreyImageView out{g_frame, cam.intrinsics().width, cam.intrinsics().height,
                                 cam.intrinsics().width};
  sim::RenderOptions options;
  options.noise_sigma = static_cast<float>(config.noise_sigma);
  options.noise_seed = config.seed;
  options.frame_index = static_cast<std::uint32_t>(index);
  if (sim::renderImage(scene, state, cam.intrinsics(), T_WC, out, options) != Status::kOk) return false;
  *image = out.view();
  return true;
}

// The marker's corners in frame `index`, exactly (Scene::markerCorners
// through the ground-truth pose); false when one is within `margin_px` of
// the image border or behind the camera.
bool trueCorners(const SyntheticCameraConfig& config, int index, double margin_px, Vec2<double> uv[4],
                 double yaw_rad = 0.0) {
  SyntheticCamera cam(config, g_scratch, sizeof g_scratch);
  if (cam.open() != Status::kOk) return false;
  CameraModel<double> model;
  if (model.init(cam.intrinsics()) != Status::kOk) return false;
  Pose<double> T_WC;
  if (cam.groundTruth(index, &T_WC) != Status::kOk) return false;
  T_WC.q_WC = quatMultiply<double>(T_WC.q_WC, quatFromRotationVector<double>(Vec3<double>(0, yaw_rad, 0), nullptr));
  Vec3<double> X_W[4];
  sim::Scene::markerCorners(X_W);
  for (int k = 0; k < 4; ++k) {
    bool ok = false;
    uv[k] = test::projectWorld(model, T_WC, X_W[k], &ok);
    if (!ok || !model.inImage(uv[k], margin_px)) return false;
  }
  return true;
}

// The camera model of a synthetic configuration.
CameraModel<double> modelOf(const SyntheticCameraConfig& config) {
  SyntheticCamera cam(config, g_scratch, sizeof g_scratch);
  REQUIRE(cam.open() == Status::kOk);
  CameraModel<double> model;
  REQUIRE(model.init(cam.intrinsics()) == Status::kOk);
  return model;
}

SquareMarkerDetector<double>& detectorFor(const SyntheticCameraConfig& config,
                                          const SquareMarkerParams& params = SquareMarkerParams{}) {
  static SquareMarkerDetector<double> detector;  // 12 KiB: static, as firmware would own it
  REQUIRE(detector.init(modelOf(config), params) == Status::kOk);
  return detector;
}

double worstCornerError(const SquareMarkerDetection<double>& d, const Vec2<double> truth[4]) {
  double worst = 0.0;
  for (int k = 0; k < 4; ++k) worst = std::fmax(worst, (d.corner_uv[k] - truth[k]).norm());
  return worst;
}

// Copies `image` into g_scratch and returns the view of the copy.
MutableGreyImageView copyOf(const GreyImageView& image) {
  for (int y = 0; y < image.height; ++y) std::memcpy(g_scratch + y * image.width, image.row(y), image.width);
  return MutableGreyImageView{g_scratch, image.width, image.height, image.width};
}

// A 3x3 binomial blur (1 2 1)² / 16, `passes` times, in place.
void blur(const MutableGreyImageView& image, int passes) {
  static std::uint8_t row_copy[3][752];
  for (int p = 0; p < passes; ++p) {
    for (int y = 1; y + 1 < image.height; ++y) {
      if (y == 1) {
        std::memcpy(row_copy[0], image.row(0), image.width);
        std::memcpy(row_copy[1], image.row(1), image.width);
      }
      std::memcpy(row_copy[(y + 1) % 3], image.row(y + 1), image.width);
      const std::uint8_t* a = row_copy[(y - 1) % 3];
      const std::uint8_t* b = row_copy[y % 3];
      const std::uint8_t* c = row_copy[(y + 1) % 3];
      for (int x = 1; x + 1 < image.width; ++x) {
        const int v = (a[x - 1] + 2 * a[x] + a[x + 1]) + 2 * (b[x - 1] + 2 * b[x] + b[x + 1]) +
                      (c[x - 1] + 2 * c[x] + c[x + 1]);
        image.row(y)[x] = static_cast<std::uint8_t>((v + 8) / 16);
      }
    }
  }
}

SyntheticCameraConfig railAt(int width, int height) {
  SyntheticCameraConfig c;
  c.width = width;
  c.height = height;
  return c;
}

}  // namespace

TEST_CASE("the marker's corners are found within 0.5 px, named in marker order, at two sizes") {
  for (const int scale : {1, 2}) {
    CAPTURE(scale);
    const SyntheticCameraConfig config = scale == 1 ? railAt(424, 240) : railAt(752, 480);
    GreyImageView image;
    REQUIRE(renderFrame(config, 0, &image));
    Vec2<double> truth[4];
    REQUIRE(trueCorners(config, 0, 2.0, truth));
    SquareMarkerDetector<double>& detector = detectorFor(config);
    SquareMarkerDetection<double> d;
    REQUIRE(detector.detect(image, &d) == Status::kOk);
    CHECK(worstCornerError(d, truth) < 0.5);
    CHECK(d.edge_rms_px < 0.2f);
    CHECK(d.contrast > 150.0f);  // the scene's 20 and 235, blurred a little by the lens
    CHECK(detector.decoded() == 1);
    MESSAGE("frame 0, " << config.width << "x" << config.height << ": worst corner "
                        << worstCornerError(d, truth) << " px, side " << d.side_px << " px, edge RMS "
                        << d.edge_rms_px << " px");
  }
}

TEST_CASE("under sensor noise and blur the corners stay within 0.5 px") {
  SyntheticCameraConfig config = railAt(752, 480);
  Vec2<double> truth[4];
  REQUIRE(trueCorners(config, 0, 2.0, truth));
  SquareMarkerDetector<double>& detector = detectorFor(config);
  for (const double noise : {2.0, 6.0}) {
    for (const int passes : {0, 1, 3}) {
      CAPTURE(noise);
      CAPTURE(passes);
      config.noise_sigma = noise;
      GreyImageView image;
      REQUIRE(renderFrame(config, 0, &image));
      const MutableGreyImageView blurred = copyOf(image);
      blur(blurred, passes);
      SquareMarkerDetection<double> d;
      REQUIRE(detector.detect(blurred.view(), &d) == Status::kOk);
      CHECK(worstCornerError(d, truth) < 0.5);
    }
  }
}

TEST_CASE("seen at an angle along the hand-held path, each detection is within 0.5 px or refused") {
  SyntheticCameraConfig config = railAt(424, 240);
  config.trajectory = sim::TrajectoryKind::kHandHeld;
  config.noise_sigma = 2.0;
  SquareMarkerDetector<double>& detector = detectorFor(config);
  int in_view = 0, found = 0;
  double worst = 0.0;
  for (int index = 0; index < 300; index += 10) {
    Vec2<double> truth[4];
    if (!trueCorners(config, index, 12.0, truth)) continue;
    ++in_view;
    GreyImageView image;
    REQUIRE(renderFrame(config, index, &image));
    SquareMarkerDetection<double> d;
    const Status st = detector.detect(image, &d);
    REQUIRE((st == Status::kOk || st == Status::kNotFound));
    if (st != Status::kOk) continue;
    ++found;
    CAPTURE(index);
    CHECK(worstCornerError(d, truth) < 0.5);
    worst = std::fmax(worst, worstCornerError(d, truth));
  }
  MESSAGE("hand-held frames with the marker in view: " << in_view << ", detected " << found
                                                       << ", worst corner " << worst << " px");
  REQUIRE(in_view >= 10);
  CHECK(found >= (9 * in_view) / 10);
}

TEST_CASE("an occluder over an edge, a corner or the code gives the corners within 0.5 px or a refusal") {
  const SyntheticCameraConfig config = railAt(752, 480);
  GreyImageView image;
  REQUIRE(renderFrame(config, 0, &image));
  Vec2<double> truth[4];
  REQUIRE(trueCorners(config, 0, 2.0, truth));
  SquareMarkerDetector<double>& detector = detectorFor(config);
  // A grey disc (a finger) at points of the marker: each corner, each edge's
  // middle, and the centre, at three radii.
  const Vec2<double> centre = 0.25 * (truth[0] + truth[1] + truth[2] + truth[3]);
  const double side = (truth[1] - truth[0]).norm();
  int refused = 0, kept = 0, kept_small = 0;
  for (int place = 0; place < 9; ++place) {
    const Vec2<double> at = place < 4 ? truth[place]
                                      : (place < 8 ? 0.5 * (truth[place - 4] + truth[(place - 3) % 4]) : centre);
    for (const double radius : {0.05, 0.1, 0.2}) {
      CAPTURE(place);
      CAPTURE(radius);
      const MutableGreyImageView occluded = copyOf(image);
      const double r = radius * side;
      for (int y = 0; y < occluded.height; ++y)
        for (int x = 0; x < occluded.width; ++x)
          if ((Vec2<double>(x, y) - at).norm() < r) occluded.at(x, y) = 110;
      SquareMarkerDetection<double> d;
      const Status st = detector.detect(occluded.view(), &d);
      REQUIRE((st == Status::kOk || st == Status::kNotFound));
      if (st == Status::kOk) {
        ++kept;
        CHECK(worstCornerError(d, truth) < 0.5);
      } else {
        ++refused;
      }
      if (radius < 0.07 && st == Status::kOk) ++kept_small;
    }
  }
  MESSAGE("occluded markers: " << kept << " found within 0.5 px (" << kept_small << " of the 9 smallest discs), "
                                << refused << " refused");
  CHECK(refused > 0);      // a larger finger over a corner takes the corner away
  CHECK(kept_small >= 6);  // a small one leaves most of each edge to fit (measured: 8 of 9)
}

TEST_CASE("no marker is reported where there is none: the room's walls, the checker pattern") {
  // The camera of the rail's frame 0 and of frame 200 turned about its
  // vertical, so that it sees each wall and the front wall's checker
  // pattern (black squares on white, the marker's near kin) but no marker.
  SyntheticCameraConfig config = railAt(424, 240);
  config.switches.repeated_pattern = true;
  config.noise_sigma = 2.0;
  SquareMarkerDetector<double>& detector = detectorFor(config);
  int frames = 0, quads = 0;
  for (const int index : {0, 200}) {
    for (int step = 0; step < 24; ++step) {
      const double yaw = 0.2618 * step;  // 15 degrees
      Vec2<double> truth[4];
      if (trueCorners(config, index, -80.0, truth, yaw)) continue;  // any part of it in view
      GreyImageView image;
      REQUIRE(renderFrame(config, index, &image, yaw));
      SquareMarkerDetection<double> d;
      CAPTURE(index);
      CAPTURE(step);
      CHECK(detector.detect(image, &d) == Status::kNotFound);
      quads += detector.stats().quads;
      ++frames;
    }
  }
  MESSAGE("views without the marker: " << frames << ", square contours in them " << quads);
  CHECK(frames >= 20);
}

// Paints a marker-like square (white margin, black border, the 3x3 `code`
// inside, 1 = black) of `side` px with its top-left at (x0, y0).
void paintSquare(const MutableGreyImageView& image, int x0, int y0, int side, const std::uint8_t code[9]) {
  const int margin = int(std::lround(kSquareMarkerMargin * side)), border = int(std::lround(kSquareMarkerBorder * side));
  for (int y = y0 - margin; y < y0 + side + margin; ++y)
    for (int x = x0 - margin; x < x0 + side + margin; ++x) {
      const int i = x - x0, j = y - y0;
      std::uint8_t g = 235;
      if (i >= 0 && j >= 0 && i < side && j < side) {
        g = 20;
        if (i >= border && j >= border && i < side - border && j < side - border) {
          const int cell = (side - 2 * border) / 3;
          const int ci = std::min(2, (i - border) / cell), cj = std::min(2, (j - border) / cell);
          g = code[cj * 3 + ci] ? 20 : 235;
        }
      }
      image.at(x, y) = g;
    }
}

TEST_CASE("a black square whose code is not the marker's is refused, though its contour is a square") {
  const SyntheticCameraConfig config = railAt(424, 240);
  GreyImageView image;
  REQUIRE(renderFrame(config, 0, &image, 1.5708));  // the right wall: no marker
  SquareMarkerDetector<double>& detector = detectorFor(config);
  std::uint8_t mirrored[9], flipped[9], blank[9] = {}, full[9], rotated[9];
  for (int c = 0; c < 9; ++c) {
    mirrored[c] = kSquareMarkerCode[(c / 3) * 3 + (2 - c % 3)];
    flipped[c] = kSquareMarkerCode[c] ^ (c == 4 ? 1 : 0);
    full[c] = 1;
    rotated[c] = kSquareMarkerCode[(2 - c % 3) * 3 + c / 3];  // a quarter turn
  }
  SquareMarkerDetection<double> d;
  {
    const MutableGreyImageView painted = copyOf(image);
    paintSquare(painted, 150, 60, 90, kSquareMarkerCode);
    REQUIRE(detector.detect(painted.view(), &d) == Status::kOk);  // the painter paints markers
    CHECK(d.corner_uv[0].x() < d.corner_uv[1].x());              // and upright ones
    CHECK(d.corner_uv[1].y() < d.corner_uv[2].y());
  }
  {
    const MutableGreyImageView painted = copyOf(image);
    paintSquare(painted, 150, 60, 90, rotated);
    REQUIRE(detector.detect(painted.view(), &d) == Status::kOk);  // turned: found, its corners named turned
    // Its code turned a quarter clockwise: the marker's top-left corner is
    // the painted top-right one (pixels 150..239 are black: the edge is at
    // 239.5), and its corners run on clockwise from there.
    CHECK((d.corner_uv[0] - Vec2<double>(239.5, 59.5)).norm() < 1.0);
    CHECK((d.corner_uv[1] - Vec2<double>(239.5, 149.5)).norm() < 1.0);
    CHECK((d.corner_uv[2] - Vec2<double>(149.5, 149.5)).norm() < 1.0);
  }
  const std::uint8_t* decoys[4] = {mirrored, flipped, blank, full};
  for (int k = 0; k < 4; ++k) {
    CAPTURE(k);
    const MutableGreyImageView painted = copyOf(image);
    paintSquare(painted, 150, 60, 90, decoys[k]);
    CHECK(detector.detect(painted.view(), &d) == Status::kNotFound);
    CHECK(detector.stats().quads >= 1);
  }
}

TEST_CASE("the detector refuses bad calls and bad frames, and a spent budget is no detection") {
  const SyntheticCameraConfig config = railAt(424, 240);
  GreyImageView image;
  REQUIRE(renderFrame(config, 0, &image));
  SquareMarkerDetector<double> fresh;
  SquareMarkerDetection<double> d;
  CHECK(fresh.detect(image, &d) == Status::kBadState);
  CameraModel<double> invalid;
  CHECK(fresh.init(invalid, SquareMarkerParams{}) == Status::kInvalidArgument);
  const CameraModel<double> model = modelOf(config);
  SquareMarkerParams bad;
  bad.min_side_px = 10;
  CHECK(fresh.init(model, bad) == Status::kInvalidArgument);
  bad = SquareMarkerParams{};
  bad.max_edge_rms_px = NAN;
  CHECK(fresh.init(model, bad) == Status::kInvalidArgument);
  bad = SquareMarkerParams{};
  bad.max_trace_steps = 10;
  CHECK(fresh.init(model, bad) == Status::kInvalidArgument);
  REQUIRE(fresh.init(model, SquareMarkerParams{}) == Status::kOk);
  CHECK(fresh.detect(image, nullptr) == Status::kInvalidArgument);
  GreyImageView smaller = image;
  smaller.width -= 1;
  CHECK(fresh.detect(smaller, &d) == Status::kBadData);
  CHECK(fresh.detect(GreyImageView{}, &d) == Status::kBadData);
  // The textured room has thousands of dark blobs: a budget of 1 000 steps
  // runs out before the marker is reached, and says so.
  SquareMarkerParams tight;
  tight.max_trace_steps = 1000;
  REQUIRE(fresh.init(model, tight) == Status::kOk);
  CHECK(fresh.detect(image, &d) == Status::kBudgetExhausted);
  REQUIRE(fresh.init(model, SquareMarkerParams{}) == Status::kOk);
  REQUIRE(fresh.detect(image, &d) == Status::kOk);
  MESSAGE("frame 0: " << fresh.stats().contours_traced << " contours, " << fresh.stats().quads
                      << " quads, " << fresh.stats().trace_steps << " trace steps");
}

TEST_CASE("the marker's reference points place its corners in W as the scene does") {
  const SyntheticCameraConfig config = railAt(424, 240);
  GreyImageView image;
  REQUIRE(renderFrame(config, 0, &image));
  SquareMarkerDetector<double>& detector = detectorFor(config);
  SquareMarkerDetection<double> d;
  REQUIRE(detector.detect(image, &d) == Status::kOk);
  Vec3<double> X_W[4];
  sim::Scene::markerCorners(X_W);
  const Vec3<double> centre = 0.25 * (X_W[0] + X_W[1] + X_W[2] + X_W[3]);
  ReferencePoint<double> refs[4];
  REQUIRE(squareMarkerReferencePoints(d, 2.0 * double(sim::RoomLayout::kMarkerHalf_m), centre, refs) ==
          Status::kOk);
  for (int k = 0; k < 4; ++k) CHECK((refs[k].X_W - X_W[k]).norm() < 1e-6);
  CHECK(squareMarkerReferencePoints(d, 0.0, centre, refs) == Status::kInvalidArgument);
  CHECK(squareMarkerReferencePoints(d, 0.5, Vec3<double>(NAN, 0, 0), refs) == Status::kInvalidArgument);
}

TEST_CASE("small markers: found with their corners from the smallest side the edge search takes") {
  // Painted near the image centre, where the lens bends a painted straight
  // edge least; the painted corners are the pixel boundaries.
  const SyntheticCameraConfig config = railAt(424, 240);
  GreyImageView image;
  REQUIRE(renderFrame(config, 0, &image, 1.5708));
  SquareMarkerParams params;
  params.min_side_px = 20;
  SquareMarkerDetector<double>& detector = detectorFor(config, params);
  for (const int side : {20, 26, 30, 40, 60}) {
    CAPTURE(side);
    const MutableGreyImageView painted = copyOf(image);
    const int x0 = 212 - side / 2, y0 = 120 - side / 2;
    paintSquare(painted, x0, y0, side, kSquareMarkerCode);
    SquareMarkerDetection<double> d;
    const Status st = detector.detect(painted.view(), &d);
    if (side < 26) {
      CHECK(st == Status::kNotFound);  // below what the edge search takes: refused, not guessed
      continue;
    }
    REQUIRE(st == Status::kOk);
    const Vec2<double> truth[4] = {{x0 - 0.5, y0 - 0.5}, {x0 + side - 0.5, y0 - 0.5},
                                   {x0 + side - 0.5, y0 + side - 0.5}, {x0 - 0.5, y0 + side - 0.5}};
    CHECK(worstCornerError(d, truth) < 0.5);
    MESSAGE("painted side " << side << " px: worst corner " << worstCornerError(d, truth) << " px");
  }
}
