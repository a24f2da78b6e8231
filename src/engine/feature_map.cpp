// SPEC §8: the bounded map's bookkeeping and aging-out.
#include <didslam/feature_map.hpp>
#include <didslam/state_layout.hpp>

#include <algorithm>

namespace didslam {

template <typename C>
Status FeatureMap<C>::add(Filter<C>& filter, const Vec6<S>& y, const Mat<S, 6, 13>& J_y_xv,
                          const Mat6<S>& P_extra, const Patch& patch,
                          const GreyImageView& image, const Quat<S>& q_WC, const Vec2<S>& uv,
                          std::uint32_t frame, bool reference) {
  const Status st =
      add(filter, y, J_y_xv, -1, Mat6<S>::Zero(), P_extra, patch, image, q_WC, uv, frame);
  if (st == Status::kOk) entries_[filter.featureCount() - 1].reference = reference;
  return st;
}

template <typename C>
Status FeatureMap<C>::add(Filter<C>& filter, const Vec6<S>& y, const Mat<S, 6, 13>& J_y_xv,
                          int source, const Mat6<S>& J_src, const Mat6<S>& P_extra,
                          const Patch& patch, const GreyImageView& image, const Quat<S>& q_WC,
                          const Vec2<S>& uv, std::uint32_t frame) {
  int slot = -1;
  const Status st = filter.addFeature(y, J_y_xv, source, J_src, P_extra, &slot);
  if (st != Status::kOk) return st;
  Entry& e = entries_[slot];
  e = Entry{};
  e.id = next_id_++;
  e.patch = patch;
  static_cast<void>(e.source.sample(image, float(uv(0)), float(uv(1))));
  e.q_source = q_WC;
  e.last_matched = frame;
  e.visible = true;
  e.uv = uv;
  return Status::kOk;
}

template <typename C>
Status FeatureMap<C>::addClone(Filter<C>& filter, const Mat<S, 6, 13>& J, const Mat6<S>& P_extra,
                               std::uint32_t frame) {
  int slot = -1;
  const Status st = filter.addFeature(Vec6<S>::Zero(), J, P_extra, &slot);
  if (st != Status::kOk) return st;
  Entry& e = entries_[slot];
  e = Entry{};
  e.id = next_id_++;
  e.last_matched = frame;
  e.clone = true;
  return Status::kOk;
}

template <typename C>
int FeatureMap<C>::cloneOf(std::uint32_t frame, int n) const {
  for (int i = 0; i < n; ++i)
    if (entries_[i].clone && entries_[i].last_matched == frame) return i;
  return -1;
}

template <typename C>
int FeatureMap<C>::cloneCount(int n) const {
  int count = 0;
  for (int i = 0; i < n; ++i) count += entries_[i].clone ? 1 : 0;
  return count;
}

template <typename C>
Status FeatureMap<C>::removeAt(Filter<C>& filter, int slot) {
  const Status st = filter.removeFeature(slot);
  if (st != Status::kOk) return st;
  // The filter compacts x and P; the entries follow, keeping slot order.
  for (int i = slot; i < filter.featureCount(); ++i) entries_[i] = entries_[i + 1];
  return Status::kOk;
}

template <typename C>
int FeatureMap<C>::ageOut(Filter<C>& filter, std::uint32_t frame, int age_max, int reject_max) {
  // Features not validated for age_max frames, or rejected reject_max frames
  // in a row (moving objects, repeated texture), leave; reference points
  // only when long unmatched (ageOut's contract).
  int removed = 0;
  for (int i = filter.featureCount() - 1; i >= 0; --i) {
    const Entry& e = entries_[i];
    if (e.clone) continue;
    const std::uint32_t age = frame - e.last_matched;
    const bool leaves = e.reference ? age > std::uint32_t(kReferenceAgeFactor * age_max)
                                    : age > std::uint32_t(age_max) || e.rejections >= reject_max;
    if (leaves) {
      if (removeAt(filter, i) == Status::kOk) ++removed;
    }
  }
  return removed;
}

template <typename C>
void FeatureMap<C>::recordValidation(const Measurement<S>* meas, const std::uint8_t* accepted,
                                     int m, bool updated, std::uint32_t frame) {
  for (int j = 0; j < m; ++j) {
    Entry& e = entries_[meas[j].feature];
    if (accepted[j] && updated) {
      e.last_matched = frame;
      e.rejections = 0;
    } else if (!accepted[j]) {
      ++e.rejections;
    }
  }
}

template <typename C>
int FeatureMap<C>::visibleCount(int n) const {
  int count = 0;
  for (int i = 0; i < n; ++i) count += entries_[i].visible ? 1 : 0;
  return count;
}

template <typename C>
int FeatureMap<C>::longestUnseen(int n) const {
  int slot = -1;
  for (int i = 0; i < n; ++i)
    if (!entries_[i].visible && !entries_[i].clone &&
        (slot < 0 || entries_[i].last_matched < entries_[slot].last_matched))
      slot = i;
  return slot;
}

template <typename C>
typename C::Scalar FeatureMap<C>::medianVisibleInverseDepth(const Filter<C>& filter,
                                                            S fallback) const {
  S rho[kMaxFeatures];
  int n = 0;
  for (int i = 0; i < filter.featureCount(); ++i)
    if (entries_[i].visible && filter.feature(i)(StateLayout::kRho) > S(0))
      rho[n++] = filter.feature(i)(StateLayout::kRho);
  if (n == 0) return fallback;
  std::nth_element(rho, rho + n / 2, rho + n);
  return rho[n / 2];
}

template class FeatureMap<ConfigF>;
template class FeatureMap<ConfigD>;

}  // namespace didslam
