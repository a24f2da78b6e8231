// The process noise from the velocity corrections (noise_adaptation.hpp):
// its estimate on corrections of known spread, its floor, its cap, its
// memory and what it ignores.
#include <didslam/noise_adaptation.hpp>
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <random>

using namespace didslam;

TEST_CASE("the adapted noise recovers the impulses' sigma from the corrections they cause") {
  // Corrections drawn as the impulses of sigma_a = 3 m/s^2, sigma_alpha = 9
  // rad/s^2 over dt: per axis N(0, (sigma dt)^2). The mean of |d|^2 / (3
  // dt^2) is then sigma^2.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double dt = 1.0 / 30, sa = 3.0, salpha = 9.0;
  NoiseAdaptation<double> a;
  double sum_a = 0, sum_alpha = 0;
  const int frames = 4000;
  for (int k = 0; k < frames; ++k) {
    const Vec3<double> dv(n01(rng) * sa * dt, n01(rng) * sa * dt, n01(rng) * sa * dt);
    const Vec3<double> dw(n01(rng) * salpha * dt, n01(rng) * salpha * dt, n01(rng) * salpha * dt);
    const Vec3<double> v0(0.1, 0.2, -0.3), w0(0.5, -0.4, 0.2);
    a.observe(v0, w0, v0 + dv, w0 + dw, dt, 0.7);
    sum_a += a.sigmaA() * a.sigmaA();
    sum_alpha += a.sigmaAlpha() * a.sigmaAlpha();
  }
  CHECK(std::sqrt(sum_a / frames) == doctest::Approx(sa).epsilon(0.05));
  CHECK(std::sqrt(sum_alpha / frames) == doctest::Approx(salpha).epsilon(0.05));

  // The noise it asks for: never below the configured, at most max_factor times it.
  const MotionNoise<double> low = a.noise(MotionNoise<double>{0.5, 1.0}, 3.0);
  CHECK(low.sigma_a == 3.0 * 0.5);      // capped: 3 x 0.5 below the estimate
  CHECK(low.sigma_alpha == 3.0 * 1.0);  // capped: 3 x 1
  const MotionNoise<double> high = a.noise(MotionNoise<double>{50.0, 90.0}, 3.0);
  CHECK(high.sigma_a == 50.0);  // the floor
  CHECK(high.sigma_alpha == 90.0);
  // Configured at half the estimate: the estimate itself (between 1x and 3x).
  const MotionNoise<double> mid =
      a.noise(MotionNoise<double>{0.5 * a.sigmaA(), 0.5 * a.sigmaAlpha()}, 3.0);
  CHECK(mid.sigma_a == a.sigmaA());
  CHECK(mid.sigma_alpha == a.sigmaAlpha());
}

TEST_CASE("the adapted noise follows a burst with its memory and forgets on clear") {
  NoiseAdaptation<double> a;
  const double dt = 0.05;
  const Vec3<double> z = Vec3<double>::Zero();
  CHECK(a.sigmaA() == 0.0);
  CHECK(a.sigmaAlpha() == 0.0);
  // One correction of |dw| = 0.3 rad/s: alpha^2 = 0.09 / (3 dt^2) = 12,
  // weighted 1 - memory = 0.25.
  a.observe(z, z, z, Vec3<double>(0.3, 0, 0), dt, 0.75);
  CHECK(a.sigmaAlpha() * a.sigmaAlpha() == doctest::Approx(0.25 * 12.0));
  CHECK(a.sigmaA() == 0.0);
  // Then no correction: the mean decays by the memory each frame.
  a.observe(z, z, z, z, dt, 0.75);
  CHECK(a.sigmaAlpha() * a.sigmaAlpha() == doctest::Approx(0.75 * 0.25 * 12.0));
  // Non-finite input and a bad dt change nothing.
  const double before = a.sigmaAlpha();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  a.observe(z, z, z, Vec3<double>(nan, 0, 0), dt, 0.75);
  a.observe(z, z, z, Vec3<double>(1, 0, 0), 0.0, 0.75);
  a.observe(z, z, z, Vec3<double>(1, 0, 0), nan, 0.75);
  CHECK(a.sigmaAlpha() == before);
  // Memory 0: the last frame alone.
  a.observe(z, z, Vec3<double>(0.15, 0, 0), z, dt, 0.0);
  CHECK(a.sigmaA() * a.sigmaA() == doctest::Approx(0.0225 / (3 * dt * dt)));
  CHECK(a.sigmaAlpha() == 0.0);
  a.clear();
  CHECK(a.sigmaA() == 0.0);
  CHECK(a.sigmaAlpha() == 0.0);
}
