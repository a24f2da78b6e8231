// RelocalisationMap: the world points a lost engine searches for (SPEC §8a)
// — the position and patch of each well-estimated feature when it left the
// state, in a fixed capacity with a stated replacement policy.
#pragma once

#include <cstdint>

#include <didslam/config.hpp>
#include <didslam/patch.hpp>
#include <didslam/status.hpp>
#include <didslam/types.hpp>

namespace didslam {

/// At most Config::kMaxRelocPoints points. A point is kept under the id of
/// the feature it came from: keeping a feature again (it re-entered the map
/// after a relocalisation and left once more) replaces its point with the
/// newer estimate. When full, a new point replaces the one kept longest ago
/// (the least recent frame; ties, the lower slot): a lost camera is most
/// likely near where it last saw the scene.
template <typename ConfigT>
class RelocalisationMap {
 public:
  using Config = ConfigT;
  using S = typename Config::Scalar;
  static constexpr int kCapacity = Config::kMaxRelocPoints;

  /// Pixels only (the statistics are recomputed when searched): 121 B of
  /// patch, not Patch's 144.
  struct Point {
    Vec3<S> X_W = Vec3<S>::Zero();   ///< world position, metres
    S sigma_m = S(0);                ///< sqrt(trace) of its 3x3 covariance when kept
    std::uint32_t feature_id = 0;    ///< the feature it was (or now is) in the map
    std::uint32_t frame = 0;         ///< the frame it was kept in
    std::uint8_t pixels[Patch::kPixels] = {};  ///< its patch, row-major
  };

  /// Forget every point (a new metric start).
  void clear() { count_ = 0; }
  /// Keeps X_W (sigma_m its uncertainty) with the pixels of `patch` under
  /// feature_id, kept in `frame`. kInvalidArgument for an invalid patch,
  /// kNonFinite for a NaN/Inf, kCapacityExceeded in a build with capacity 0.
  Status keep(const Vec3<S>& X_W, S sigma_m, const Patch& patch, std::uint32_t feature_id,
              std::uint32_t frame);
  /// Point `slot` is a feature of the map again, under a new id (after a
  /// relocalisation): keeping that feature later replaces this point.
  void rebind(int slot, std::uint32_t feature_id) { points_[slot].feature_id = feature_id; }

  int count() const { return count_; }
  const Point& operator[](int slot) const { return points_[slot]; }

 private:
  Point points_[kCapacity > 0 ? kCapacity : 1];
  int count_ = 0;
};

extern template class RelocalisationMap<ConfigF>;
extern template class RelocalisationMap<ConfigD>;

}  // namespace didslam
