// `didslam run --marker`: the square marker's corners as reference points.
#include "marker_start.hpp"

namespace didslam::tool {

template <typename S>
bool MarkerStart<S>::init(const CameraIntrinsics<double>& calibration, double side_m,
                          const Vec3<double>& centre_W, std::string* error) {
  CameraIntrinsics<S> k = castIntrinsics<S>(calibration);
  CameraModel<S> model;
  if (model.init(k) != Status::kOk || detector_.init(model, SquareMarkerParams{}) != Status::kOk) {
    *error = "--marker: the calibration is not usable by the marker detector";
    return false;
  }
  side_m_ = S(side_m);
  centre_W_ = centre_W.cast<S>();
  return true;
}

template <typename S>
bool MarkerStart<S>::find(const GreyImageView& image, ReferencePoint<S> refs[4]) {
  ++attempts_;
  SquareMarkerDetection<S> marker;
  last_ = detector_.detect(image, &marker);
  if (last_ != Status::kOk) return false;
  last_ = squareMarkerReferencePoints(marker, side_m_, centre_W_, refs);
  if (last_ != Status::kOk) return false;
  ++found_;
  return true;
}

template class MarkerStart<float>;

}  // namespace didslam::tool
