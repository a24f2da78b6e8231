// `didslam run --marker SIZE_M`: the start nobody has to click (issue 13).
// The square marker (include/didslam/square_marker.hpp) is looked for in
// each frame until it is seen; its four corners are the metric start's
// reference points, and a lost engine is started again from them whenever
// the marker is back in view, in the same world frame.
#pragma once

#include <string>

#include <didslam/camera_model.hpp>
#include <didslam/pose.hpp>
#include <didslam/square_marker.hpp>

namespace didslam::tool {

template <typename S>
class MarkerStart {
 public:
  /// side_m: the black square's side; centre_W: its centre in W (the
  /// marker's x and y along W's). False with a message for a calibration
  /// the detector cannot use.
  bool init(const CameraIntrinsics<double>& calibration, double side_m, const Vec3<double>& centre_W,
            std::string* error);

  /// The four reference points when the marker is in `image`.
  bool find(const GreyImageView& image, ReferencePoint<S> refs[4]);

  long attempts() const { return attempts_; }
  long found() const { return found_; }
  /// The status of the last find(): kOk, kNotFound, kBudgetExhausted, …
  Status lastStatus() const { return last_; }

 private:
  SquareMarkerDetector<S> detector_;
  S side_m_ = S(0);
  Vec3<S> centre_W_ = Vec3<S>::Zero();
  long attempts_ = 0, found_ = 0;
  Status last_ = Status::kNotFound;
};

extern template class MarkerStart<float>;

}  // namespace didslam::tool
