// Scene: textures are seeded and non-repetitive, rays find the right face,
// switches stay in their regions, the time-varying state is deterministic.
#include <doctest/doctest.h>

#include <didslam/sim/scene.hpp>

#include <cmath>

using namespace didslam;
using namespace didslam::sim;
using L = RoomLayout;

TEST_CASE("scene: a ray from inside the room leaves through the face it points at") {
  const Scene scene(7);
  const SceneFrame f = scene.frameState(0, 0.0);
  const Vec3<float> o(0.1f, 0.2f, 0.3f);
  struct Case { Vec3<float> d; Surface s; float t; };
  const Case cases[] = {
      {{1, 0, 0}, Surface::kRightWall, L::kMaxX - 0.1f}, {{-1, 0, 0}, Surface::kLeftWall, 0.1f - L::kMinX},
      {{0, 1, 0}, Surface::kFloor, L::kMaxY - 0.2f},     {{0, -1, 0}, Surface::kCeiling, 0.2f - L::kMinY},
      {{0, 0, 2}, Surface::kFrontWall, (L::kMaxZ - 0.3f) / 2}, {{0, 0, -1}, Surface::kBackWall, 0.3f - L::kMinZ},
  };
  for (const Case& c : cases) {
    const RayHit hit = scene.castRay(f, o, c.d);
    CHECK(hit.surface == c.s);
    CHECK(hit.t == doctest::Approx(c.t).epsilon(1e-5));
  }
  // Outside the room, looking away from it: nothing.
  CHECK(scene.castRay(f, Vec3<float>(0, 0, 10), Vec3<float>(0, 0, 1)).surface == Surface::kNone);
}

TEST_CASE("scene: textures are seeded, differ between surfaces and do not repeat") {
  const Scene a(1), b(1), c(2);
  const SceneFrame f{};
  int differ_seed = 0, differ_surface = 0, differ_shift = 0, n = 0;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) {
      const float s = -1.9f + 0.09f * float(i), t = -1.3f + 0.06f * float(j);
      if (L::kMarkerRect.contains(s, t)) continue;
      const float ga = a.intensity(f, Surface::kLeftWall, s, t, 0.0f);
      CHECK(ga == b.intensity(f, Surface::kLeftWall, s, t, 0.0f));
      differ_seed += std::fabs(ga - c.intensity(f, Surface::kLeftWall, s, t, 0.0f)) > 10.0f;
      differ_surface += std::fabs(ga - a.intensity(f, Surface::kRightWall, s, t, 0.0f)) > 10.0f;
      // Shifted by the coarsest texel's multiples: a tiled texture would match.
      differ_shift += std::fabs(ga - a.intensity(f, Surface::kLeftWall, s + 0.96f, t + 0.48f, 0.0f)) > 10.0f;
      sum += ga;
      sum2 += double(ga) * ga;
      ++n;
    }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  MESSAGE("wall texture: mean " << mean << ", sd " << sd << " grey levels");
  CHECK(differ_seed > n * 3 / 4);
  CHECK(differ_surface > n * 3 / 4);
  CHECK(differ_shift > n * 3 / 4);
  // High contrast, not saturated.
  CHECK(sd > 30.0);
  CHECK(mean > 90.0);
  CHECK(mean < 170.0);
}

TEST_CASE("scene: the marker is a black square on white with its corners at markerCorners") {
  const Scene scene(3);
  const SceneFrame f{};
  Vec3<double> c[4];
  Scene::markerCorners(c);
  const double h = L::kMarkerHalf_m;
  CHECK(c[0](0) == doctest::Approx(L::kMarkerCentreX - h));
  CHECK(c[0](1) == doctest::Approx(L::kMarkerCentreY - h));
  CHECK(c[2](0) == doctest::Approx(L::kMarkerCentreX + h));
  CHECK(c[2](1) == doctest::Approx(L::kMarkerCentreY + h));
  for (int k = 0; k < 4; ++k) {
    CHECK(c[k](2) == doctest::Approx(L::kMaxZ));
    // 2 cm diagonally inside the corner is the black border, 2 cm outside
    // (and along either edge, outside) the white margin.
    const double sx = c[k](0) < L::kMarkerCentreX ? 1.0 : -1.0, sy = c[k](1) < L::kMarkerCentreY ? 1.0 : -1.0;
    auto at = [&](double dx, double dy) {
      return scene.intensity(f, Surface::kFrontWall, float(c[k](0) + dx), float(c[k](1) + dy), 0.0f);
    };
    CHECK(at(0.02 * sx, 0.02 * sy) < 40.0f);
    CHECK(at(-0.02 * sx, -0.02 * sy) > 200.0f);
    CHECK(at(0.02 * sx, -0.02 * sy) > 200.0f);
    CHECK(at(-0.02 * sx, 0.02 * sy) > 200.0f);
    // Exactly on the corner the bilinear ramp is a quarter black.
    CHECK(at(0, 0) == doctest::Approx(20.0 * 0.25 + 235.0 * 0.75).epsilon(0.01));
  }
}

TEST_CASE("scene: each switch is off by default and changes only its own region") {
  const SceneSwitches none{};
  CHECK_FALSE(none.moving_object);
  CHECK_FALSE(none.repeated_pattern);
  CHECK_FALSE(none.specular_flicker);

  SceneSwitches pattern_on;
  pattern_on.repeated_pattern = true;
  SceneSwitches flicker_on;
  flicker_on.specular_flicker = true;
  const Scene base(5), pattern(5, pattern_on), flicker(5, flicker_on);
  const SceneFrame f0 = base.frameState(9, 0.6);
  int changed_pattern = 0, changed_flicker = 0, inside_pattern = 0;
  SceneFrame ff = flicker.frameState(0, 0.0);
  ff.flicker_on = true;
  ff.flicker_s = -1.2f;
  ff.flicker_t = 0.0f;
  ff.flicker_gain = 120.0f;
  for (int i = 0; i <= 200; ++i)
    for (int j = 0; j <= 130; ++j) {
      const float s = L::kMinX + 0.02f * float(i), t = L::kMinY + 0.02f * float(j);
      const float g = base.intensity(f0, Surface::kFrontWall, s, t, 0.0f);
      const bool in_pattern = L::kPatternRect.contains(s, t);
      const bool d_pattern = g != pattern.intensity(f0, Surface::kFrontWall, s, t, 0.0f);
      CHECK((!d_pattern || in_pattern));
      changed_pattern += d_pattern;
      inside_pattern += in_pattern;
      const bool d_flicker = g != flicker.intensity(ff, Surface::kFrontWall, s, t, 0.0f);
      const float ds = s - ff.flicker_s, dt = t - ff.flicker_t;
      CHECK((!d_flicker || ds * ds + dt * dt < L::kFlickerRadius_m * L::kFlickerRadius_m));
      changed_flicker += d_flicker;
      // The switches never touch other surfaces.
      CHECK(base.intensity(f0, Surface::kFloor, s, t, 0.0f) == pattern.intensity(f0, Surface::kFloor, s, t, 0.0f));
      CHECK(base.intensity(f0, Surface::kFloor, s, t, 0.0f) == flicker.intensity(ff, Surface::kFloor, s, t, 0.0f));
    }
  CHECK(changed_pattern > inside_pattern / 2);
  CHECK(changed_flicker > 100);
}

TEST_CASE("scene: the per-frame state is deterministic; the flicker jumps, the panel slides") {
  SceneSwitches sw;
  sw.specular_flicker = true;
  sw.moving_object = true;
  const Scene a(11, sw), b(11, sw);
  CHECK(a.frameState(0, 0.0).object_x_m == doctest::Approx(L::kObjectMinX));
  int jumps = 0, on = 0;
  for (std::uint32_t k = 0; k < 100; ++k) {
    const double t = k / 15.0;
    const SceneFrame fa = a.frameState(k, t), fb = b.frameState(k, t), next = a.frameState(k + 1, t + 1 / 15.0);
    CHECK(fa.object_x_m == fb.object_x_m);
    CHECK(fa.flicker_s == fb.flicker_s);
    CHECK(fa.flicker_gain == fb.flicker_gain);
    CHECK(fa.flicker_on == fb.flicker_on);
    CHECK(fa.object_x_m >= L::kObjectMinX - 1e-6f);
    CHECK(fa.object_x_m <= L::kObjectMaxX + 1e-6f);
    CHECK(L::kFlickerCentreRect.contains(fa.flicker_s, fa.flicker_t));
    jumps += std::fabs(next.flicker_s - fa.flicker_s) > 0.05f;
    on += fa.flicker_on;
  }
  CHECK(jumps > 80);
  CHECK(on > 60);
  CHECK(on < 100);
  // Without the switch there is no flicker.
  CHECK_FALSE(Scene(11).frameState(3, 0.2).flicker_on);
}
