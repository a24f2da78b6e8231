// FeatureMap: the bounded map of SPEC §8 — what the engine keeps beside each
// feature of the filter state (stable id, patch, last validated match,
// rejections in a row, where it is seen this frame), and the aging-out that
// keeps the map, and so the per-frame cost, bounded.
#pragma once

#include <cstdint>
#include <type_traits>

#include <didslam/config.hpp>
#include <didslam/filter.hpp>
#include <didslam/patch.hpp>
#include <didslam/patch_source.hpp>
#include <didslam/status.hpp>
#include <didslam/types.hpp>

namespace didslam {

/// Slot i of the map describes feature i of the filter: the two are added
/// and removed together (add(), removeAt()), so slot order is the filter's.
template <typename ConfigT>
class FeatureMap {
 public:
  using Config = ConfigT;
  using S = typename Config::Scalar;
  static constexpr int kMaxFeatures = Config::kMaxFeatures;

  /// Members by decreasing alignment (the quaternion's 16 bytes first, the
  /// flag last), so padding is only at the end: 560 B in float, not 576.
  struct Entry {
    /// The camera's orientation when the feature entered the map, and its
    /// neighbourhood then (source): the template once the camera has rolled
    /// (SPEC §4).
    Quat<S> q_source = Quat<S>(S(1), S(0), S(0), S(0));
    Patch patch;                     ///< ZNCC template, from the first detection
    std::conditional_t<Config::kRolledPatches, PatchSource, NoPatchSource> source;
    Vec2<S> uv = Vec2<S>::Zero();    ///< predicted (or matched) pixel this frame
    std::uint32_t id = 0;            ///< stable over the run, counting up from 0
    std::uint32_t last_matched = 0;  ///< frame of the last validated match
    int rejections = 0;              ///< consecutive validator rejections
    bool visible = false;            ///< predicted inside the image this frame
    /// A reference point of the metric start (SPEC §9): see ageOut().
    bool reference = false;
    /// Not a feature but a pose clone (SPEC §7, addClone()): never
    /// predicted, matched, aged out or given up for room; last_matched is
    /// the frame whose pose it copies.
    bool clone = false;
  };
  /// How many times age_max a reference point may go unmatched.
  static constexpr int kReferenceAgeFactor = 4;

  /// Forget every entry and restart the ids at 0 (the filter is reset apart).
  void clear() { next_id_ = 0; }

  /// Appends y with its covariance to the filter (Filter::addFeature) and
  /// its entry, seen at uv in image from orientation q_WC and counted as
  /// matched in frame; its source is taken there (left invalid near the
  /// border: its patch is then never rotated). The filter's statuses:
  /// kCapacityExceeded (N_max held), kNonFinite, kNotPositiveDefinite; on
  /// failure neither changes.
  /// `reference`: a reference point of the metric start (Entry::reference).
  Status add(Filter<Config>& filter, const Vec6<S>& y, const Mat<S, 6, 13>& J_y_xv,
             const Mat6<S>& P_extra, const Patch& patch, const GreyImageView& image,
             const Quat<S>& q_WC, const Vec2<S>& uv, std::uint32_t frame, bool reference = false);

  /// The same for a feature anchored to the pose clone in slot `source`
  /// (Filter::addFeature with a source, J_src = dy/dclone).
  Status add(Filter<Config>& filter, const Vec6<S>& y, const Mat<S, 6, 13>& J_y_xv, int source,
             const Mat6<S>& J_src, const Mat6<S>& P_extra, const Patch& patch,
             const GreyImageView& image, const Quat<S>& q_WC, const Vec2<S>& uv,
             std::uint32_t frame);

  /// SPEC §7, beyond the paper: appends a stochastic clone of the current
  /// pose, c = [δr, δθ] (the world-frame errors of the pose as it is now:
  /// r_true = r + δr, q_true = exp(δθ) ⊗ q), at zero, with J (6x13) its
  /// Jacobian in the camera state and P_extra a small floor that keeps P
  /// definite. The candidates detected in `frame` keep their pose 1 as it is
  /// now; the filter corrects it through the clone's correlations, so a
  /// promoted feature's anchor is correlated with the camera as it truly is.
  /// The filter's statuses (kCapacityExceeded when N_max slots are held).
  Status addClone(Filter<Config>& filter, const Mat<S, 6, 13>& J, const Mat6<S>& P_extra,
                  std::uint32_t frame);
  /// The slot, of the filter's n, of the clone of `frame`'s pose; -1 if none.
  int cloneOf(std::uint32_t frame, int n) const;
  /// Pose clones among the filter's n slots.
  int cloneCount(int n) const;

  /// Removes feature slot from the filter and its entry; later slots move
  /// down one, in order. kNotFound for a slot not in the filter.
  Status removeAt(Filter<Config>& filter, int slot);

  /// SPEC §8: removes the features not validated for more than age_max
  /// frames before frame, or rejected reject_max frames in a row. Returns
  /// how many left. A reference point is the map's metric anchor, its
  /// world position known: a rejection refuses a match, not the point, so
  /// it is never removed for rejections, and it ages out only after
  /// kReferenceAgeFactor x age_max frames unmatched. (Out of view, it can
  /// still be the one the engine's makeRoom gives up for the scene in
  /// view, as any feature.) Pose clones stay (their candidates' store
  /// removes them). age_max up to 1e8 (the product stays an int).
  int ageOut(Filter<Config>& filter, std::uint32_t frame, int age_max, int reject_max);

  /// After the validator: each of the m measurements (meas[j].feature a
  /// slot) accepted by an update that took place counts as matched in frame
  /// and clears its rejections; each rejected one adds a rejection. An
  /// accepted pair whose update was skipped changes nothing.
  void recordValidation(const Measurement<S>* meas, const std::uint8_t* accepted, int m,
                        bool updated, std::uint32_t frame);

  /// Features predicted inside the image this frame, of the filter's n.
  int visibleCount(int n) const;

  /// The slot, of the filter's n, of the feature out of view this frame
  /// that was validated longest ago (the lowest slot on ties); -1 when every
  /// feature is in view. Pose clones are not features and are not chosen.
  int longestUnseen(int n) const;

  /// The median inverse depth of the visible features (anchor-relative,
  /// close enough for a prior); fallback when none is visible.
  S medianVisibleInverseDepth(const Filter<Config>& filter, S fallback) const;

  Entry& operator[](int slot) { return entries_[slot]; }
  const Entry& operator[](int slot) const { return entries_[slot]; }

 private:
  Entry entries_[kMaxFeatures];
  std::uint32_t next_id_ = 0;
};

extern template class FeatureMap<ConfigF>;
extern template class FeatureMap<ConfigD>;

}  // namespace didslam
