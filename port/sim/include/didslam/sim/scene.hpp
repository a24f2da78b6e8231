// Scene: the textured room the synthetic camera looks at (SPEC §12,
// "Simulation"), and the switches that inject what breaks data association
// (paper Fig. 7): a moving textured object, a wall of repeated pattern,
// specular flicker.
//
// World W (as the measurement-level sim): x right, y down, z forward; the
// camera starts near the origin looking along +z at the front wall. The room
// is the axis-aligned box RoomLayout; every surface carries its own seeded
// multi-octave value-noise texture, so no two places look alike. The marker
// is a black square with a 3x3 inner code on a white margin, on the front
// wall; its four outer corners are the reference points (SPEC §9).
//
// Textures are procedural functions sampled on texel grids (lattice values
// from an integer hash) with bilinear interpolation, so the scene needs no
// texture memory: a Scene is a few dozen bytes.
#pragma once

#include <cstdint>

#include <didslam/types.hpp>

namespace didslam::sim {

/// What a ray can hit.
enum class Surface : std::uint8_t {
  kNone = 0,      ///< nothing (the ray left the room: the camera is outside it)
  kFloor,         ///< y = kMaxY
  kCeiling,       ///< y = kMinY
  kLeftWall,      ///< x = kMinX
  kRightWall,     ///< x = kMaxX
  kFrontWall,     ///< z = kMaxZ, carries the marker, the pattern and the flicker
  kBackWall,      ///< z = kMinZ
  kMovingObject,  ///< the sliding textured panel (switch moving_object)
};
constexpr int kSurfaceCount = 8;

/// Each switch is off by default; all are seeded and deterministic.
struct SceneSwitches {
  bool moving_object = false;     ///< a textured panel sliding through the view
  /// s: the panel waits at its left end (out of view of both trajectories'
  /// start) until this time, then sweeps. 0: it sweeps from the first frame.
  double moving_object_start_s = 0.0;
  bool repeated_pattern = false;  ///< a checkerboard region on the front wall
  bool specular_flicker = false;  ///< a bright blob jumping about the front wall
};

/// An axis-aligned rectangle in a surface's (s, t) coordinates, metres.
struct SurfaceRect {
  float s0, s1, t0, t1;
  constexpr bool contains(float s, float t) const { return s >= s0 && s <= s1 && t >= t0 && t <= t1; }
};

/// The fixed geometry, metres in W. Surface coordinates (s, t): front and
/// back walls (x, y), side walls (z, y), floor and ceiling (x, z), the moving
/// panel (x - x_object, y - kObjectCentreY).
struct RoomLayout {
  static constexpr float kMinX = -2.0f, kMaxX = 2.0f;
  static constexpr float kMinY = -1.4f, kMaxY = 1.2f;  // ceiling, floor (y down)
  static constexpr float kMinZ = -1.5f, kMaxZ = 2.8f;  // back, front wall
  // Marker on the front wall: black square of half side kMarkerHalf_m,
  // white margin to kMarkerMarginHalf_m, 3x3 code inside kMarkerCodeHalf_m.
  static constexpr float kMarkerCentreX = 0.0f, kMarkerCentreY = -0.1f;
  static constexpr float kMarkerHalf_m = 0.25f;
  static constexpr float kMarkerMarginHalf_m = 0.32f;
  static constexpr float kMarkerCodeHalf_m = 0.15f;
  static constexpr float kMarkerTexel_m = 0.01f;
  static constexpr SurfaceRect kMarkerRect{kMarkerCentreX - kMarkerMarginHalf_m,
                                           kMarkerCentreX + kMarkerMarginHalf_m,
                                           kMarkerCentreY - kMarkerMarginHalf_m,
                                           kMarkerCentreY + kMarkerMarginHalf_m};
  // Repeated pattern (front wall): checker cells of kPatternCell_m.
  static constexpr SurfaceRect kPatternRect{0.55f, 1.85f, -1.2f, 1.0f};
  static constexpr float kPatternCell_m = 0.08f;
  // Specular flicker (front wall): the blob centre stays in kFlickerCentreRect;
  // its radius is kFlickerRadius_m, so it never leaves kFlickerRect.
  static constexpr SurfaceRect kFlickerCentreRect{-1.6f, -0.7f, -0.8f, 0.6f};
  static constexpr float kFlickerRadius_m = 0.18f;
  static constexpr SurfaceRect kFlickerRect{-1.6f - 0.18f, -0.7f + 0.18f, -0.8f - 0.18f, 0.6f + 0.18f};
  // Moving panel: parallel to the front wall at z = kObjectZ, centre x in
  // [kObjectMinX, kObjectMaxX] (SceneFrame::object_x_m).
  static constexpr float kObjectZ = 1.5f;
  static constexpr float kObjectHalfWidth_m = 0.25f, kObjectHalfHeight_m = 0.25f;
  static constexpr float kObjectCentreY = 0.1f;
  static constexpr float kObjectMinX = -1.4f, kObjectMaxX = 1.0f;
  static constexpr double kObjectPeriod_s = 10.0;
};

/// The time-varying part of the scene at one frame.
struct SceneFrame {
  float object_x_m = RoomLayout::kObjectMinX;  ///< panel centre x, W
  bool flicker_on = false;
  float flicker_s = 0.0f, flicker_t = 0.0f;  ///< blob centre, front-wall (x, y)
  float flicker_gain = 0.0f;                 ///< grey levels added at the centre
};

/// Where a ray meets the scene: the surface, the ray parameter t (the point
/// is r_W + t d_W for the d_W cast) and the surface coordinates (s, t).
struct RayHit {
  Surface surface = Surface::kNone;
  float t = 0.0f;
  float s_m = 0.0f, t_m = 0.0f;
};

/// Octaves of every surface's value noise (the texture's detail levels).
constexpr int kTextureOctaves = 4;

/// The four lattice values of the cell one octave of one texture sampled
/// last. Neighbouring pixels mostly fall in the same cell (a 0.24 m texel
/// spans tens of pixels at 2 m), so the renderer keeps these instead of
/// hashing the same four lattice points again: the values and the arithmetic
/// are the same, so the image is bit-identical with or without the cache.
struct LatticeCell {
  std::uint32_t key = 0;
  std::int32_t i = 0, j = 0;
  bool filled = false;
  float v00 = 0.0f, v10 = 0.0f, v01 = 0.0f, v11 = 0.0f;
};

/// One renderer's cells, per surface and octave (a few hundred bytes, on
/// the caller's stack). Start each image with a fresh one.
struct TextureCache {
  LatticeCell cell[kSurfaceCount][kTextureOctaves];
};

/// Invariant: immutable after construction; every query is a pure function
/// of (seed, switches, arguments). Constructors cannot fail.
class Scene {
 public:
  explicit Scene(std::uint64_t seed, SceneSwitches switches = SceneSwitches{});

  const SceneSwitches& switches() const { return switches_; }
  std::uint64_t seed() const { return seed_; }

  /// The moving panel's position and the flicker blob at a frame (frame
  /// index seeds the flicker; t_s drives the panel).
  SceneFrame frameState(std::uint32_t frame_index, double t_s) const;

  /// The marker's outer corners in W (metres), in image order for a camera
  /// facing the front wall: top-left, top-right, bottom-right, bottom-left.
  static void markerCorners(Vec3<double> corners_W[4]);

  /// The first surface along r_W + t d_W, t > 0 (d_W need not be unit).
  RayHit castRay(const SceneFrame& frame, const Vec3<float>& r_W, const Vec3<float>& d_W) const;

  /// Grey level in [0, 255] of a surface at (s, t), as the renderer samples
  /// it. footprint_m is the size of a pixel on the surface: texture octaves
  /// finer than it fade out (a cheap mip-map against aliasing); 0 = full
  /// detail.
  float intensity(const SceneFrame& frame, Surface surface, float s_m, float t_m,
                  float footprint_m) const;
  /// The same grey level, reusing and refreshing the lattice cells in
  /// *cache (the renderer's per-pixel path; nullptr = no cache).
  float intensity(const SceneFrame& frame, Surface surface, float s_m, float t_m, float footprint_m,
                  TextureCache* cache) const;

  /// The (s, t) coordinates of a point of W on a surface (no bounds check).
  static void surfaceCoordinates(const SceneFrame& frame, Surface surface, const Vec3<float>& p_W,
                                 float* s_m, float* t_m);

 private:
  std::uint64_t seed_;
  SceneSwitches switches_;
  std::uint32_t texture_key_[kSurfaceCount];
  float brightness_offset_[kSurfaceCount];  ///< grey levels, so walls differ in mean
};

}  // namespace didslam::sim
