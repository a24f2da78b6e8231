// `didslam run --marker`: the square marker's corners as reference points.
#include "marker_start.hpp"

namespace didslam::tool {

template <typename S>
bool MarkerStart<S>::init(const CameraIntrinsics<double>& calibration, double side_m,
                          const Vec3<double>& centre_W, S sigma_px, std::string* error) {
  calibration_ = castIntrinsics<S>(calibration);
  if (camera_.init(calibration_) != Status::kOk || detector_.init(camera_, SquareMarkerParams{}) != Status::kOk) {
    *error = "--marker: the calibration is not usable by the marker detector";
    return false;
  }
  pnp_.max_rms_px = S(3) * sigma_px + S(1);  // as the metric start (startMetric)
  side_m_ = S(side_m);
  centre_W_ = centre_W.cast<S>();
  return true;
}

template <typename S>
Status MarkerStart<S>::find(const GreyImageView& image, ReferencePoint<S> refs[4]) {
  SquareMarkerDetection<S> marker;
  Status st = detector_.detect(image, &marker);
  if (st != Status::kOk) return st;
  st = squareMarkerReferencePoints(marker, side_m_, centre_W_, refs);
  if (st != Status::kOk) return st;
  PnPResult<S> pose;
  return solvePnP<S>(camera_, refs, 4, pnp_, &pose);
}

template class MarkerStart<float>;

}  // namespace didslam::tool
