// `didslam run --marker`: the square marker's corners as reference points.
#include "marker_start.hpp"

namespace didslam::tool {

template <typename S>
bool MarkerStart<S>::initCamera(const CameraIntrinsics<double>& calibration, S sigma_px) {
  calibration_ = castIntrinsics<S>(calibration);
  pnp_.max_rms_px = S(3) * sigma_px + S(1);  // as the metric start (startMetric)
  return camera_.init(calibration_) == Status::kOk;
}

template <typename S>
bool MarkerStart<S>::init(const CameraIntrinsics<double>& calibration, double side_m,
                          const Vec3<double>& centre_W, S sigma_px, std::string* error) {
  if (!initCamera(calibration, sigma_px) || detector_.init(camera_, SquareMarkerParams{}) != Status::kOk) {
    *error = "--marker: the calibration is not usable by the marker detector";
    return false;
  }
  board_mode_ = false;
  side_m_ = S(side_m);
  centre_W_ = centre_W.cast<S>();
  return true;
}

template <typename S>
bool MarkerStart<S>::initBoard(const CameraIntrinsics<double>& calibration, int squares_x, int squares_y,
                               double square_m, S sigma_px, std::string* error) {
  CheckerboardParams params;
  params.squares_x = squares_x;
  params.squares_y = squares_y;
  if (!initCamera(calibration, sigma_px) || board_detector_.init(camera_, params) != Status::kOk) {
    *error = "--board: the calibration is not usable by the board detector, or the board has both sides "
             "even or both odd (its corner squares must differ in colour)";
    return false;
  }
  board_mode_ = true;
  side_m_ = S(square_m);
  return true;
}

template <typename S>
Status MarkerStart<S>::find(const GreyImageView& image, ReferencePoint<S> refs[4]) {
  Status st;
  if (board_mode_) {
    st = board_detector_.detect(image, &board_);
    if (st != Status::kOk) return st;
    st = checkerboardReferencePoints(board_, side_m_, refs);
  } else {
    SquareMarkerDetection<S> marker;
    st = detector_.detect(image, &marker);
    if (st != Status::kOk) return st;
    st = squareMarkerReferencePoints(marker, side_m_, centre_W_, refs);
  }
  if (st != Status::kOk) return st;
  PnPResult<S> pose;
  return solvePnP<S>(camera_, refs, 4, pnp_, &pose);
}

template class MarkerStart<float>;

}  // namespace didslam::tool
