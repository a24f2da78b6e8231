// Trajectories: unit quaternions, smooth, inside the room, always looking at
// textured surfaces 1–4 m away; the rail goes back and forth over ~1 m.
#include <doctest/doctest.h>

#include <didslam/rotation.hpp>
#include <didslam/sim/scene.hpp>
#include <didslam/sim/synthetic_camera.hpp>
#include <didslam/sim/trajectory.hpp>

#include <cmath>

#include "sim_test_support.hpp"

using namespace didslam;
using namespace didslam::sim;
using L = RoomLayout;

namespace {

// The synthetic camera's lens at the paper's size (defaultIntrinsics).
CameraModel<double> syntheticLens() {
  CameraModel<double> model;
  static_cast<void>(model.init(defaultIntrinsics(424, 240)));
  return model;
}

// The translation and the rotation angle from one pose to the next.
void stepBetween(const Pose<double>& a, const Pose<double>& b, double* step_m, double* turn_rad) {
  *step_m = (b.r_WC - a.r_WC).norm();
  const Quat<double> dq =
      quatMultiply<double>(Quat<double>(a.q_WC(0), -a.q_WC(1), -a.q_WC(2), -a.q_WC(3)), b.q_WC);
  *turn_rad = rotationVectorFromQuat<double>(dq).norm();
}

// What a 9 x 5 grid of the image's pixels sees from T: the nearest and
// farthest surface (widening min_depth, max_depth) and whether any pixel
// sees `surface`. False when a ray leaves the room.
bool surveyView(const Scene& scene, const SceneFrame& f, const CameraModel<double>& model,
                const Pose<double>& T, Surface surface, double* min_depth, double* max_depth,
                bool* sees_surface) {
  *sees_surface = false;
  for (int gy = 0; gy <= 4; ++gy)
    for (int gx = 0; gx <= 8; ++gx) {
      Vec3<double> d_W = Vec3<double>::Zero();
      if (!test::pixelRay(model, T, Vec2<double>(gx * 423.0 / 8, gy * 239.0 / 4), &d_W)) return false;
      const RayHit hit = scene.castRay(f, T.r_WC.cast<float>(), d_W.cast<float>());
      if (hit.surface == Surface::kNone) return false;
      *sees_surface = *sees_surface || hit.surface == surface;
      const double depth = double(hit.t) * d_W.norm();
      *min_depth = depth < *min_depth ? depth : *min_depth;
      *max_depth = depth > *max_depth ? depth : *max_depth;
    }
  return true;
}

}  // namespace

TEST_CASE("trajectory: both stay in the room looking at surfaces 1-4 m away, smoothly") {
  const CameraModel<double> model = syntheticLens();
  REQUIRE(model.valid());
  SceneSwitches sw;
  sw.moving_object = true;
  const Scene scene(1, sw);
  for (TrajectoryKind kind : {TrajectoryKind::kRail, TrajectoryKind::kHandHeld}) {
    double min_depth = 1e9, max_depth = 0, max_step = 0, max_turn = 0, min_x = 1e9, max_x = -1e9;
    Pose<double> prev = trajectoryPose(kind, 0.0);
    for (int i = 0; i < 1800; ++i) {  // two minutes at 15 fps
      const double t = i / 15.0;
      const Pose<double> T = trajectoryPose(kind, t);
      CHECK(T.q_WC.norm() == doctest::Approx(1.0).epsilon(1e-12));
      CHECK(T.r_WC(0) > L::kMinX + 1.0);
      CHECK(T.r_WC(0) < L::kMaxX - 1.0);
      CHECK(T.r_WC(1) > L::kMinY + 0.5);
      CHECK(T.r_WC(1) < L::kMaxY - 0.5);
      CHECK(T.r_WC(2) > L::kMinZ + 1.0);
      min_x = T.r_WC(0) < min_x ? T.r_WC(0) : min_x;
      max_x = T.r_WC(0) > max_x ? T.r_WC(0) : max_x;
      double step = 0, turn = 0;
      stepBetween(prev, T, &step, &turn);
      max_step = step > max_step ? step : max_step;
      max_turn = turn > max_turn ? turn : max_turn;
      prev = T;
      if (i % 10) continue;
      bool back = false;
      REQUIRE(surveyView(scene, scene.frameState(std::uint32_t(i), t), model, T, Surface::kBackWall,
                         &min_depth, &max_depth, &back));
      CHECK(!back);
    }
    MESSAGE(doctest::String(kind == TrajectoryKind::kRail ? "rail" : "hand-held") << ": distance to the surfaces seen "
            << min_depth << " to " << max_depth << " m; x from " << min_x << " to " << max_x
            << " m; per frame at most " << max_step << " m and " << max_turn * 57.29578 << " deg");
    CHECK(min_depth > 1.0);
    CHECK(max_depth < 4.1);  // the image corners on the front wall, 1.3 x 3 m
    CHECK(max_step < 0.03);  // < 0.45 m/s
    CHECK(max_turn < 0.02);  // < 17 deg/s
    if (kind == TrajectoryKind::kRail) {
      CHECK(min_x == doctest::Approx(-0.5 * kRailLength_m).epsilon(1e-3));
      CHECK(max_x == doctest::Approx(0.5 * kRailLength_m).epsilon(1e-3));
    }
  }
}

TEST_CASE("trajectory: the rail is straight along x, moves at near-constant speed and reverses smoothly") {
  int reversals = 0;
  double prev_v = 0, max_dv = 0;
  int near_constant = 0, moving = 0;
  for (int i = 1; i < 600; ++i) {
    const Pose<double> a = trajectoryPose(TrajectoryKind::kRail, (i - 1) / 15.0);
    const Pose<double> b = trajectoryPose(TrajectoryKind::kRail, i / 15.0);
    CHECK(b.r_WC(1) == 0.0);
    CHECK(b.r_WC(2) == 0.0);
    const double v = (b.r_WC(0) - a.r_WC(0)) * 15.0;
    if (i > 1) {
      reversals += (v > 0) != (prev_v > 0);
      const double dv = std::fabs(v - prev_v);
      max_dv = dv > max_dv ? dv : max_dv;
    }
    if (std::fabs(v) > 0.05) {
      ++moving;
      near_constant += std::fabs(std::fabs(v) - 0.23) < 0.05;
    }
    prev_v = v;
  }
  MESSAGE("rail: " << reversals << " reversals in 40 s, largest speed change per frame " << max_dv << " m/s");
  CHECK(reversals >= 7);
  CHECK(reversals <= 9);
  CHECK(max_dv < 0.06);  // no jerk at the ends: < 0.9 m/s²
  CHECK(near_constant > moving / 2);
}

TEST_CASE("trajectory: the sweep turns every feature out of view, inside the room, from rest") {
  const CameraModel<double> model = syntheticLens();
  REQUIRE(model.valid());
  const Scene scene(1);
  const TrajectoryKind kind = TrajectoryKind::kSweep;
  // At rest at the start: the first frame's step is far below the flight's.
  const Pose<double> p0 = trajectoryPose(kind, 0.0), p1 = trajectoryPose(kind, 1 / 15.0);
  CHECK((p1.r_WC - p0.r_WC).norm() < 0.002);
  CHECK(p0.r_WC.norm() == 0.0);
  double min_depth = 1e9, max_depth = 0, max_step = 0, max_turn = 0;
  int away = 0, sampled = 0;
  Pose<double> prev = p0;
  for (int i = 0; i < 1800; ++i) {  // two minutes at 15 fps
    const double t = i / 15.0;
    const Pose<double> T = trajectoryPose(kind, t);
    CHECK(T.q_WC.norm() == doctest::Approx(1.0).epsilon(1e-12));
    CHECK(std::fabs(T.r_WC(0)) < 1.0);
    CHECK(std::fabs(T.r_WC(1)) < 0.2);
    CHECK(std::fabs(T.r_WC(2)) < 0.6);
    double step = 0, turn = 0;
    stepBetween(prev, T, &step, &turn);
    max_step = step > max_step ? step : max_step;
    max_turn = turn > max_turn ? turn : max_turn;
    prev = T;
    if (i % 5) continue;
    bool front = false;
    REQUIRE(surveyView(scene, scene.frameState(std::uint32_t(i), t), model, T, Surface::kFrontWall,
                       &min_depth, &max_depth, &front));
    away += !front;
    ++sampled;
  }
  MESSAGE("sweep: distance to the surfaces seen " << min_depth << " to " << max_depth << " m; per frame at most "
          << max_step << " m and " << max_turn * 57.29578 << " deg; the front wall out of view in " << away
          << " of " << sampled << " samples");
  CHECK(min_depth > 0.8);
  CHECK(max_depth < 5.0);
  CHECK(max_step < 0.035);  // < 0.53 m/s
  CHECK(max_turn < 0.05);   // < 43 deg/s
  // The map must be replaced: the front wall (the marker's and the start's
  // features) is out of the whole image for a good share of the flight.
  CHECK(away > sampled / 5);
}
