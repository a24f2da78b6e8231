// Renderer: bit-identical for a seed, the ground truth agrees with the
// pixels, the marker corners are where the reference points say, and each
// switch changes the image only where its object is.
#include <doctest/doctest.h>

#include <didslam/sim/random.hpp>
#include <didslam/sim/render.hpp>
#include <didslam/sim/synthetic_camera.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "sim_test_support.hpp"
#include "support/slow_build.hpp"

using namespace didslam;
using namespace didslam::sim;
using namespace didslam::test;
using L = RoomLayout;

namespace {

std::uint8_t g_a[kSimWidth * kSimHeight];
std::uint8_t g_b[kSimWidth * kSimHeight];

MutableGreyImageView viewOf(std::uint8_t* data) { return MutableGreyImageView{data, kSimWidth, kSimHeight, kSimWidth}; }

Pose<double> facingFront() { return trajectoryPose(TrajectoryKind::kRail, 0.0); }

}  // namespace

TEST_CASE("render: same seed gives bit-identical frames, another seed with noise does not") {
  const CameraIntrinsics<double> k = defaultIntrinsics(kSimWidth, kSimHeight);
  SceneSwitches all;
  all.moving_object = all.repeated_pattern = all.specular_flicker = true;
  RenderOptions noisy;
  noisy.noise_sigma = 3.0f;
  noisy.noise_seed = 42;
  noisy.frame_index = 17;
  const Pose<double> T = trajectoryPose(TrajectoryKind::kHandHeld, 17 / 15.0);
  const Scene s1(42, all), s2(42, all);
  REQUIRE(renderImage(s1, s1.frameState(17, 17 / 15.0), k, T, viewOf(g_a), noisy) == Status::kOk);
  REQUIRE(renderImage(s2, s2.frameState(17, 17 / 15.0), k, T, viewOf(g_b), noisy) == Status::kOk);
  CHECK(std::memcmp(g_a, g_b, sizeof g_a) == 0);

  // Only the noise seed differs: the noise field differs, by about sigma.
  RenderOptions other = noisy;
  other.noise_seed = 43;
  REQUIRE(renderImage(s1, s1.frameState(17, 17 / 15.0), k, T, viewOf(g_b), other) == Status::kOk);
  int differ = 0;
  double sq = 0;
  for (int i = 0; i < kSimWidth * kSimHeight; ++i) {
    differ += g_a[i] != g_b[i];
    sq += double(int(g_a[i]) - int(g_b[i])) * double(int(g_a[i]) - int(g_b[i]));
  }
  const double rms = std::sqrt(sq / (kSimWidth * kSimHeight));
  MESSAGE("noise sigma 3: rms difference of two noise fields " << rms << " (expect about 3 sqrt 2)");
  CHECK(differ > kSimWidth * kSimHeight / 2);
  CHECK(rms > 3.0);
  CHECK(rms < 5.5);

  // Noise off: the seed of the noise does not matter.
  RenderOptions exact;
  exact.noise_seed = 1;
  REQUIRE(renderImage(s1, s1.frameState(17, 17 / 15.0), k, T, viewOf(g_a), exact) == Status::kOk);
  exact.noise_seed = 2;
  REQUIRE(renderImage(s1, s1.frameState(17, 17 / 15.0), k, T, viewOf(g_b), exact) == Status::kOk);
  CHECK(std::memcmp(g_a, g_b, sizeof g_a) == 0);
}

TEST_CASE("render: a world point on a surface is rendered at its projected pixel") {
  // Points drawn on the visible walls and floor are projected with
  // CameraModel::project (the forward model, independent of the renderer's
  // per-pixel inverse); the image there, bilinearly interpolated, must equal
  // the texture at the point sampled directly, up to the bilinear error of
  // interpolating between pixel centres.
  const CameraIntrinsics<double> k = defaultIntrinsics(kSimWidth, kSimHeight);
  CameraModel<double> model;
  REQUIRE(model.init(k) == Status::kOk);
  const Scene scene(9);
  for (TrajectoryKind kind : {TrajectoryKind::kRail, TrajectoryKind::kHandHeld}) {
    const double t_s = 3.7;
    const Pose<double> T = trajectoryPose(kind, t_s);
    const SceneFrame f = scene.frameState(55, t_s);
    REQUIRE(renderImage(scene, f, k, T, viewOf(g_a)) == Status::kOk);
    const GreyImageView img = viewOf(g_a).view();
    Random rng(123);
    int tested = 0, within = 0;
    double err_sum = 0, err_shifted_sum = 0;
    for (int n = 0; n < 4000 && tested < 400; ++n) {
      // A random pixel gives a point on whatever surface it sees; the point
      // is then re-projected forward, so what is tested is the forward model.
      const Vec2<double> uv0(rng.uniform(3, kSimWidth - 4), rng.uniform(3, kSimHeight - 4));
      Vec3<double> d_W = Vec3<double>::Zero();
      REQUIRE(pixelRay(model, T, uv0, &d_W));
      const RayHit hit = scene.castRay(f, T.r_WC.cast<float>(), d_W.cast<float>());
      REQUIRE(hit.surface != Surface::kNone);
      const Vec3<double> X_W = T.r_WC + double(hit.t) * d_W;
      bool ok = false;
      const Vec2<double> uv = projectWorld(model, T, X_W, &ok);
      REQUIRE(ok);
      CHECK((uv - uv0).norm() < 0.01);
      // The footprint the renderer uses, from the geometry: distance / (f cos).
      const Vec3<double> ray = X_W - T.r_WC;
      const int axis = hit.surface == Surface::kFloor || hit.surface == Surface::kCeiling ? 1
                       : hit.surface == Surface::kLeftWall || hit.surface == Surface::kRightWall ? 0 : 2;
      const double footprint = ray.norm() * ray.norm() / (k.fx * std::fabs(ray(axis)));
      float s_m, t_m;
      Scene::surfaceCoordinates(f, hit.surface, X_W.cast<float>(), &s_m, &t_m);
      const double truth = scene.intensity(f, hit.surface, s_m, t_m, float(footprint));
      const double rendered = sampleBilinear(img, uv(0), uv(1));
      const double shifted = sampleBilinear(img, uv(0) + 1.5, uv(1) + 1.0);  // a pose 1.8 px off
      double lo = 255, hi = 0;
      for (int dj = 0; dj <= 1; ++dj)
        for (int di = 0; di <= 1; ++di) {
          const double g = img.at(int(uv(0)) + di, int(uv(1)) + dj);
          lo = g < lo ? g : lo;
          hi = g > hi ? g : hi;
        }
      const double err = std::fabs(rendered - truth);
      within += err <= 1.0 + 0.25 * (hi - lo);
      err_sum += err;
      err_shifted_sum += std::fabs(shifted - truth);
      ++tested;
    }
    const double mean = err_sum / tested, mean_shifted = err_shifted_sum / tested;
    MESSAGE(doctest::String(kind == TrajectoryKind::kRail ? "rail" : "hand-held") << ": mean |image - texture| " << mean
            << " grey levels at the projected pixel, " << mean_shifted << " 1.8 px off");
    CHECK(tested == 400);
    // 97-98 % on x86-64; on ARM fused multiply-adds round the float texture
    // lattice differently and 96 % is measured, so the bound is 95 %.
    CHECK(within >= tested * 95 / 100);
    CHECK(mean < 2.5);
    CHECK(mean_shifted > 4.0 * mean);  // the control: a wrong pose is visibly wrong
  }
}

TEST_CASE("render: the reference points sit on the marker's corners in frame 0") {
  static std::uint8_t buffer[kSimWidth * kSimHeight];
  for (TrajectoryKind kind : {TrajectoryKind::kRail, TrajectoryKind::kHandHeld}) {
    SyntheticCameraConfig c;
    c.trajectory = kind;
    SyntheticCamera cam(c, buffer, sizeof buffer);
    REQUIRE(cam.open() == Status::kOk);
    CameraFormat fmt;
    REQUIRE(cam.configure(CameraRequest{}, &fmt) == Status::kOk);
    REQUIRE(cam.start() == Status::kOk);
    Frame frame;
    REQUIRE(cam.acquire(0, &frame) == Status::kOk);
    ReferencePoint<double> ref[4];
    REQUIRE(cam.referencePoints(ref, 4) == 4);
    Vec2<double> centre = Vec2<double>::Zero();
    for (const auto& r : ref) centre += 0.25 * r.uv;
    for (int j = 0; j < 4; ++j) {
      const Vec2<double> uv = ref[j].uv;
      CAPTURE(j);
      CHECK(uv(0) > 10);
      CHECK(uv(1) > 10);
      CHECK(uv(0) < kSimWidth - 11);
      CHECK(uv(1) < kSimHeight - 11);
      // Unit steps along the diagonal towards the marker centre and out.
      const Vec2<double> in = (centre - uv).cwiseSign();
      auto at = [&](double du, double dv) { return sampleBilinear(frame.image, uv(0) + du, uv(1) + dv); };
      const double inside = at(2.5 * in(0), 2.5 * in(1));
      const double outside = at(-2.5 * in(0), -2.5 * in(1));
      const double beside_a = at(2.5 * in(0), -2.5 * in(1));  // outside across one edge
      const double beside_b = at(-2.5 * in(0), 2.5 * in(1));  // …and across the other
      CAPTURE(inside);
      CAPTURE(outside);
      CHECK(inside < 70);
      CHECK(outside > 180);
      CHECK(beside_a > 180);
      CHECK(beside_b > 180);
      // The corner itself is on the ramp: about a quarter of the way to black.
      CHECK(at(0, 0) > 120);
      CHECK(at(0, 0) < 220);
    }
    CHECK(cam.release() == Status::kOk);
  }
}

namespace {

// Renders the same pose and frame state with and without one switch and
// checks every changed pixel's ray lands in `region` (a predicate on the
// pixel's double-precision ray); returns the number of changed pixels.
template <typename InRegion>
int changedPixels(const SceneSwitches& sw, const SceneFrame& f, const Pose<double>& T, InRegion inRegion,
                  int* outside) {
  const CameraIntrinsics<double> k = defaultIntrinsics(kSimWidth, kSimHeight);
  CameraModel<double> model;
  REQUIRE(model.init(k) == Status::kOk);
  const Scene off(21), on(21, sw);
  REQUIRE(renderImage(off, f, k, T, viewOf(g_a)) == Status::kOk);
  REQUIRE(renderImage(on, f, k, T, viewOf(g_b)) == Status::kOk);
  int changed = 0;
  *outside = 0;
  for (int v = 0; v < kSimHeight; ++v)
    for (int u = 0; u < kSimWidth; ++u) {
      if (g_a[v * kSimWidth + u] == g_b[v * kSimWidth + u]) continue;
      ++changed;
      Vec3<double> d_W = Vec3<double>::Zero();
      REQUIRE(pixelRay(model, T, Vec2<double>(u, v), &d_W));
      if (!inRegion(d_W)) ++*outside;
    }
  return changed;
}

bool onFrontWallIn(const Pose<double>& T, const Vec3<double>& d_W, const SurfaceRect& r, double margin) {
  Vec3<double> p;
  return rayPlane(T, d_W, 2, L::kMaxZ, &p) && p(0) >= r.s0 - margin && p(0) <= r.s1 + margin &&
         p(1) >= r.t0 - margin && p(1) <= r.t1 + margin;
}

}  // namespace

TEST_CASE("render: each switch changes the image only where its object is") {
  const Pose<double> T = facingFront();
  constexpr double kMargin = 0.003;  // m: float rays against double ones
  SUBCASE("moving object") {
    SceneSwitches sw;
    sw.moving_object = true;
    SceneFrame f;
    f.object_x_m = -0.6f;
    int outside = 0;
    const int changed = changedPixels(sw, f, T, [&](const Vec3<double>& d) {
      Vec3<double> p;
      return rayPlane(T, d, 2, L::kObjectZ, &p) &&
             std::fabs(p(0) - f.object_x_m) <= L::kObjectHalfWidth_m + kMargin &&
             std::fabs(p(1) - L::kObjectCentreY) <= L::kObjectHalfHeight_m + kMargin;
    }, &outside);
    MESSAGE("moving object: " << changed << " pixels changed, " << outside << " outside the panel");
    CHECK(changed > 2000);
    CHECK(outside == 0);
  }
  SUBCASE("repeated pattern") {
    SceneSwitches sw;
    sw.repeated_pattern = true;
    int outside = 0;
    const int changed = changedPixels(sw, SceneFrame{}, T, [&](const Vec3<double>& d) {
      return onFrontWallIn(T, d, L::kPatternRect, kMargin);
    }, &outside);
    MESSAGE("repeated pattern: " << changed << " pixels changed, " << outside << " outside its region");
    CHECK(changed > 3000);
    CHECK(outside == 0);
  }
  SUBCASE("specular flicker") {
    SceneSwitches sw;
    sw.specular_flicker = true;
    SceneFrame f;
    f.flicker_on = true;
    f.flicker_s = -1.0f;
    f.flicker_t = 0.1f;
    f.flicker_gain = 150.0f;
    int outside = 0;
    const int changed = changedPixels(sw, f, T, [&](const Vec3<double>& d) {
      return onFrontWallIn(T, d, L::kFlickerRect, kMargin);
    }, &outside);
    MESSAGE("specular flicker: " << changed << " pixels changed, " << outside << " outside its region");
    CHECK(changed > 300);
    CHECK(outside == 0);
  }
}

TEST_CASE("render: bad arguments are refused") {
  const CameraIntrinsics<double> k = defaultIntrinsics(kSimWidth, kSimHeight);
  const Scene scene(1);
  const SceneFrame f{};
  const Pose<double> T = facingFront();
  CHECK(renderImage(scene, f, k, T, MutableGreyImageView{}) == Status::kInvalidArgument);
  MutableGreyImageView small{g_a, 100, 100, 100};
  CHECK(renderImage(scene, f, k, T, small) == Status::kInvalidArgument);  // size differs from k
  CameraIntrinsics<double> bad = k;
  bad.fx = -1;
  CHECK(renderImage(scene, f, bad, T, viewOf(g_a)) == Status::kInvalidArgument);
  Pose<double> nan = T;
  nan.r_WC(0) = std::nan("");
  CHECK(renderImage(scene, f, k, nan, viewOf(g_a)) == Status::kNonFinite);
  // A distortion that folds over inside the image: kNotConverged, the rest rendered.
  CameraIntrinsics<double> folded = k;
  folded.k1 = -0.9;
  CHECK(renderImage(scene, f, folded, T, viewOf(g_a)) == Status::kNotConverged);
  CHECK(g_a[(kSimHeight / 2) * kSimWidth + kSimWidth / 2] != 0);
}

TEST_CASE("render: time per frame at 424x240 (printed, not asserted)" * doctest::skip(didslam::test::kSlowBuild)) {
  const CameraIntrinsics<double> k = defaultIntrinsics(kSimWidth, kSimHeight);
  SceneSwitches all;
  all.moving_object = all.repeated_pattern = all.specular_flicker = true;
  for (int variant = 0; variant < 2; ++variant) {
    const Scene scene(4, variant ? all : SceneSwitches{});
    RenderOptions o;
    o.noise_sigma = variant ? 2.0f : 0.0f;
    constexpr int kFrames = 30;
    double total_ms = 0, worst_ms = 0;
    int ok_frames = 0;
    for (int i = 0; i < kFrames; ++i) {
      const double t = i / 15.0;
      o.frame_index = std::uint32_t(i);
      const auto t0 = std::chrono::steady_clock::now();
      ok_frames += renderImage(scene, scene.frameState(std::uint32_t(i), t), k,
                               trajectoryPose(TrajectoryKind::kHandHeld, t), viewOf(g_a), o) == Status::kOk;
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      total_ms += ms;
      worst_ms = ms > worst_ms ? ms : worst_ms;
    }
    std::printf("render 424x240 %s: mean %.2f ms, worst %.2f ms per frame over %d frames\n",
                variant ? "(all switches, noise 2)" : "(plain scene)", total_ms / kFrames, worst_ms, kFrames);
    CHECK(ok_frames == kFrames);
  }
}
