// The room, its textures, the marker and the switches (paper Fig. 7).
#include <didslam/sim/random.hpp>
#include <didslam/sim/scene.hpp>
#include <didslam/square_marker.hpp>

#include <cmath>

#include "texture.hpp"

namespace didslam::sim {

namespace {

using L = RoomLayout;

constexpr float kBlack = 20.0f;   // marker and checker dark grey level
constexpr float kWhite = 235.0f;  // …and light: high contrast, short of saturation
// Value noise (mean 0.5, sd about 0.10 after four octaves) to grey levels:
// sd about 45 grey levels around 128, so patches are distinctive and corners
// strong; the rare tails clip at 0 and 255.
constexpr float kNoiseGain = 450.0f;

// The marker's 3x3 inner code is the core's start marker's
// (kSquareMarkerCode, square_marker.hpp): not symmetric under any rotation
// or flip, so the marker has one orientation, and the detector reads it.
// Its border and margin are the start marker's too.
constexpr double kRoomBorder = double(L::kMarkerHalf_m - L::kMarkerCodeHalf_m) / double(2.0f * L::kMarkerHalf_m);
constexpr double kRoomMargin = double(L::kMarkerMarginHalf_m - L::kMarkerHalf_m) / double(2.0f * L::kMarkerHalf_m);
static_assert((kRoomBorder - kSquareMarkerBorder) * (kRoomBorder - kSquareMarkerBorder) < 1e-12 &&
                  (kRoomMargin - kSquareMarkerMargin) * (kRoomMargin - kSquareMarkerMargin) < 1e-12,
              "the room's marker is the start marker (square_marker.hpp)");

// Marker texel (i, j), 0 <= i, j < kMarkerTexels, counted from the margin's
// top-left corner; texels outside are white (the margin continues).
constexpr int kMarkerTexels = 64;  // 2 * kMarkerMarginHalf_m / kMarkerTexel_m
static_assert(kMarkerTexels * L::kMarkerTexel_m > 2.0f * L::kMarkerMarginHalf_m - 1e-4f &&
                  kMarkerTexels * L::kMarkerTexel_m < 2.0f * L::kMarkerMarginHalf_m + 1e-4f,
              "the marker's texel grid must tile its margin exactly, so its edges fall on texel edges");

float markerTexel(int i, int j) {
  if (i < 0 || j < 0 || i >= kMarkerTexels || j >= kMarkerTexels) return kWhite;
  // In texels of 1 cm from the margin's corner: the black border starts 7
  // texels in (0.32 - 0.25 m), the code 17 texels in (0.32 - 0.15 m).
  const int border_lo = 7, border_hi = kMarkerTexels - 7;
  const int code_lo = 17, code_hi = kMarkerTexels - 17;
  if (i < border_lo || i >= border_hi || j < border_lo || j >= border_hi) return kWhite;
  if (i < code_lo || i >= code_hi || j < code_lo || j >= code_hi) return kBlack;
  const int cell = (code_hi - code_lo) / 3;  // 10 texels
  const int ci = (i - code_lo) / cell, cj = (j - code_lo) / cell;
  return kSquareMarkerCode[cj * 3 + ci] ? kBlack : kWhite;
}

// Checker texels of 2 cm, 4 per cell: bilinear sampling then gives edges a
// 2 cm ramp, sharp at every distance in the room yet not aliased.
constexpr float kCheckerTexel_m = 0.02f;
constexpr int kCheckerTexelsPerCell = 4;
static_assert(kCheckerTexelsPerCell * kCheckerTexel_m > L::kPatternCell_m - 1e-4f &&
                  kCheckerTexelsPerCell * kCheckerTexel_m < L::kPatternCell_m + 1e-4f,
              "checker cell = texels per cell x texel");

float checkerTexel(int i, int j) {
  // Floor division so texels left of / above the region origin keep the period.
  const int ci = (i >= 0 ? i : i - (kCheckerTexelsPerCell - 1)) / kCheckerTexelsPerCell;
  const int cj = (j >= 0 ? j : j - (kCheckerTexelsPerCell - 1)) / kCheckerTexelsPerCell;
  return ((ci + cj) & 1) ? kBlack : kWhite;
}

float clampGrey(float g) { return g < 0.0f ? 0.0f : (g > 255.0f ? 255.0f : g); }

}  // namespace

Scene::Scene(std::uint64_t seed, SceneSwitches switches) : seed_(seed), switches_(switches) {
  Random rng(seed ^ 0x5CE4E5B9D1B54A32ull);
  for (int k = 0; k < kSurfaceCount; ++k) {
    texture_key_[k] = static_cast<std::uint32_t>(rng.next() >> 32);
    brightness_offset_[k] = static_cast<float>(rng.uniform(-18.0, 18.0));
  }
}

SceneFrame Scene::frameState(std::uint32_t frame_index, double t_s) const {
  SceneFrame f;
  // The panel sweeps [kObjectMinX, kObjectMaxX] and back, starting at the
  // left end, so frame 0 leaves the marker in view; it may wait there until
  // moving_object_start_s.
  const double t_move = t_s > switches_.moving_object_start_s ? t_s - switches_.moving_object_start_s : 0.0;
  const double phase = 6.283185307179586 * t_move / L::kObjectPeriod_s;
  const double half_range = 0.5 * double(L::kObjectMaxX - L::kObjectMinX);
  f.object_x_m = static_cast<float>(double(L::kObjectMinX) + half_range * (1.0 - std::cos(phase)));
  if (switches_.specular_flicker) {
    // A fresh draw per frame: a reflection that jumps and flickers is what
    // makes a patch match somewhere it should not.
    Random rng(seed_ ^ (0xA24BAED4963EE407ull * (std::uint64_t(frame_index) + 1u)));
    f.flicker_on = rng.uniform() < 0.85;
    f.flicker_s = static_cast<float>(rng.uniform(double(L::kFlickerCentreRect.s0), double(L::kFlickerCentreRect.s1)));
    f.flicker_t = static_cast<float>(rng.uniform(double(L::kFlickerCentreRect.t0), double(L::kFlickerCentreRect.t1)));
    f.flicker_gain = static_cast<float>(rng.uniform(70.0, 170.0));
  }
  return f;
}

void Scene::markerCorners(Vec3<double> corners_W[4]) {
  const double cx = double(L::kMarkerCentreX), cy = double(L::kMarkerCentreY);
  const double h = double(L::kMarkerHalf_m), z = double(L::kMaxZ);
  corners_W[0] = Vec3<double>(cx - h, cy - h, z);
  corners_W[1] = Vec3<double>(cx + h, cy - h, z);
  corners_W[2] = Vec3<double>(cx + h, cy + h, z);
  corners_W[3] = Vec3<double>(cx - h, cy + h, z);
}

RayHit Scene::castRay(const SceneFrame& frame, const Vec3<float>& r_W, const Vec3<float>& d_W) const {
  // From inside a box a ray leaves through exactly one face: per axis the
  // face its direction points at, and the nearest of those three.
  RayHit hit;
  float best = INFINITY;
  const float lo[3] = {L::kMinX, L::kMinY, L::kMinZ};
  const float hi[3] = {L::kMaxX, L::kMaxY, L::kMaxZ};
  const Surface lo_face[3] = {Surface::kLeftWall, Surface::kCeiling, Surface::kBackWall};
  const Surface hi_face[3] = {Surface::kRightWall, Surface::kFloor, Surface::kFrontWall};
  for (int a = 0; a < 3; ++a) {
    const float d = d_W(a);
    if (d == 0.0f) continue;
    const float t = ((d > 0.0f ? hi[a] : lo[a]) - r_W(a)) / d;
    if (t > 0.0f && t < best) {
      best = t;
      hit.surface = d > 0.0f ? hi_face[a] : lo_face[a];
    }
  }
  if (hit.surface == Surface::kNone) return hit;
  hit.t = best;
  if (switches_.moving_object && d_W(2) != 0.0f) {
    const float t = (L::kObjectZ - r_W(2)) / d_W(2);
    if (t > 0.0f && t < best) {
      const float x = r_W(0) + t * d_W(0) - frame.object_x_m;
      const float y = r_W(1) + t * d_W(1) - L::kObjectCentreY;
      if (std::fabs(x) <= L::kObjectHalfWidth_m && std::fabs(y) <= L::kObjectHalfHeight_m) {
        hit.surface = Surface::kMovingObject;
        hit.t = t;
        hit.s_m = x;
        hit.t_m = y;
        return hit;
      }
    }
  }
  const Vec3<float> p = r_W + hit.t * d_W;
  surfaceCoordinates(frame, hit.surface, p, &hit.s_m, &hit.t_m);
  return hit;
}

void Scene::surfaceCoordinates(const SceneFrame& frame, Surface surface, const Vec3<float>& p_W,
                               float* s_m, float* t_m) {
  switch (surface) {
    case Surface::kFrontWall:
    case Surface::kBackWall: *s_m = p_W(0); *t_m = p_W(1); return;
    case Surface::kLeftWall:
    case Surface::kRightWall: *s_m = p_W(2); *t_m = p_W(1); return;
    case Surface::kFloor:
    case Surface::kCeiling: *s_m = p_W(0); *t_m = p_W(2); return;
    case Surface::kMovingObject:
      *s_m = p_W(0) - frame.object_x_m;
      *t_m = p_W(1) - L::kObjectCentreY;
      return;
    case Surface::kNone: break;
  }
  *s_m = 0.0f;
  *t_m = 0.0f;
}

float Scene::intensity(const SceneFrame& frame, Surface surface, float s, float t,
                       float footprint_m) const {
  return intensity(frame, surface, s, t, footprint_m, nullptr);
}

float Scene::intensity(const SceneFrame& frame, Surface surface, float s, float t, float footprint_m,
                       TextureCache* cache) const {
  const int k = static_cast<int>(surface);
  if (surface == Surface::kNone) return 0.0f;
  float g;
  if (surface == Surface::kFrontWall && L::kMarkerRect.contains(s, t)) {
    g = detail::bilinearTexels(markerTexel, (s - L::kMarkerRect.s0) / L::kMarkerTexel_m,
                               (t - L::kMarkerRect.t0) / L::kMarkerTexel_m);
  } else if (surface == Surface::kFrontWall && switches_.repeated_pattern &&
             L::kPatternRect.contains(s, t)) {
    g = detail::bilinearTexels(checkerTexel, (s - L::kPatternRect.s0) / kCheckerTexel_m,
                               (t - L::kPatternRect.t0) / kCheckerTexel_m);
  } else {
    const float n =
        detail::valueNoise(texture_key_[k], s, t, footprint_m, cache != nullptr ? cache->cell[k] : nullptr);
    g = 128.0f + brightness_offset_[k] + kNoiseGain * (n - 0.5f);
  }
  if (surface == Surface::kFrontWall && switches_.specular_flicker && frame.flicker_on) {
    // A compact bump (1 - d²/r²)², not a Gaussian: it is exactly zero outside
    // its radius, so the flicker touches only kFlickerRect.
    const float ds = s - frame.flicker_s, dt = t - frame.flicker_t;
    const float r2 = L::kFlickerRadius_m * L::kFlickerRadius_m;
    const float d2 = ds * ds + dt * dt;
    if (d2 < r2) {
      const float q = 1.0f - d2 / r2;
      g += frame.flicker_gain * q * q;
    }
  }
  return clampGrey(g);
}

}  // namespace didslam::sim
