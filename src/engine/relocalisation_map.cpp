// SPEC §8a: keeping world points for relocalisation, and replacing them.
#include <didslam/relocalisation_map.hpp>

#include <cmath>
#include <cstring>

namespace didslam {

template <typename C>
Status RelocalisationMap<C>::keep(const Vec3<S>& X_W, S sigma_m, const Patch& patch,
                                  std::uint32_t feature_id, std::uint32_t frame) {
  if (!patch.valid()) return Status::kInvalidArgument;
  if (!X_W.allFinite() || !std::isfinite(sigma_m)) return Status::kNonFinite;
  if (kCapacity == 0) return Status::kCapacityExceeded;
  int slot = -1;
  for (int j = 0; j < count_ && slot < 0; ++j)
    if (points_[j].feature_id == feature_id) slot = j;  // the same point, estimated again
  if (slot < 0 && count_ < kCapacity) slot = count_++;
  if (slot < 0) {
    slot = 0;  // full: the point kept longest ago makes room
    for (int j = 1; j < count_; ++j)
      if (points_[j].frame < points_[slot].frame) slot = j;
  }
  Point& p = points_[slot];
  p.X_W = X_W;
  p.sigma_m = sigma_m;
  p.feature_id = feature_id;
  p.frame = frame;
  std::memcpy(p.pixels, patch.pixels(), sizeof(p.pixels));
  return Status::kOk;
}

template class RelocalisationMap<ConfigF>;
template class RelocalisationMap<ConfigD>;

}  // namespace didslam
