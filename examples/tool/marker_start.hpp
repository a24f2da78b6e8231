// `didslam run --marker SIZE_M` and `--board XxY:SQUARE_M`: the start
// nobody has to click (issue 13). The square marker
// (include/didslam/square_marker.hpp) or the whole checkerboard
// (checkerboard_marker.hpp) is looked for in each frame until it is seen;
// four of its corners are the metric start's reference points, and a lost
// engine is started again from them whenever it is back in view, in the
// same world frame.
#pragma once

#include <string>

#include <didslam/camera_model.hpp>
#include <didslam/checkerboard_marker.hpp>
#include <didslam/engine_params.hpp>
#include <didslam/frame_result.hpp>
#include <didslam/image.hpp>
#include <didslam/pnp.hpp>
#include <didslam/pose.hpp>
#include <didslam/square_marker.hpp>

namespace didslam::tool {

template <typename S>
class MarkerStart {
 public:
  /// side_m: the black square's side; centre_W: its centre in W (the
  /// marker's x and y along W's); sigma_px: the engine's match noise, which
  /// bounds the PnP residual as the metric start does (SPEC §9). False with
  /// a message for a calibration the detector cannot use.
  bool init(const CameraIntrinsics<double>& calibration, double side_m, const Vec3<double>& centre_W,
            S sigma_px, std::string* error);
  /// The checkerboard of squares_x by squares_y squares of side square_m
  /// instead, in its own frame (checkerboard_marker.hpp).
  bool initBoard(const CameraIntrinsics<double>& calibration, int squares_x, int squares_y, double square_m,
                 S sigma_px, std::string* error);

  /// kOk with the four reference points when the marker (or the board) is
  /// in `image` and its corners give a pose; the detector's kNotFound or
  /// kBudgetExhausted when it is not seen; PnP's kDegenerate, kOutsideImage or kNotConverged
  /// when its corners give no pose (checked here, so that Engine::init is
  /// called only with corners it can start from); kBadData for a frame of
  /// the wrong size.
  Status find(const GreyImageView& image, ReferencePoint<S> refs[4]);

  /// Whether a start that failed with `st` should wait for the next frame
  /// (the marker not seen, or not well enough) rather than stop.
  static bool worthWaiting(Status st) {
    return st == Status::kNotFound || st == Status::kBudgetExhausted || st == Status::kDegenerate ||
           st == Status::kOutsideImage || st == Status::kNotConverged;
  }

  const CameraIntrinsics<S>& calibration() const { return calibration_; }

 private:
  bool initCamera(const CameraIntrinsics<double>& calibration, S sigma_px);

  SquareMarkerDetector<S> detector_;
  CheckerboardDetector<S> board_detector_;
  CheckerboardDetection<S> board_;
  bool board_mode_ = false;
  CameraModel<S> camera_;
  CameraIntrinsics<S> calibration_{};
  PnPParams<S> pnp_{};
  S side_m_ = S(0);
  Vec3<S> centre_W_ = Vec3<S>::Zero();
};

/// The engine as runFrameLoop sees it, with --marker: a frame on which the
/// engine is lost (or reset, without relocalisation) and the marker is in
/// view starts it again from the marker's corners (Engine::init: a fresh
/// map and relocalisation map, in the marker's world frame, the one of the
/// first start). That frame is reported "relocalised", with the four
/// corners as its inliers. An init that fails after the corners' PnP held
/// (not seen in any run) leaves the engine uninitialised; the frames after
/// it are then lost until the marker starts it.
template <typename EngineT>
struct MarkerRestartingEngine {
  using S = typename EngineT::Scalar;
  EngineT& engine;
  MarkerStart<S>* marker;  ///< null: the engine alone
  const EngineParams<S>& params;
  long* restarts;  ///< counts the restarts

  FrameResult<S> processFrame(const Frame& frame) {
    FrameResult<S> r;
    if (engine.initialised() || marker == nullptr) {
      r = engine.processFrame(frame);
    } else {
      r.state = TrackingState::kLost;
    }
    const bool lost = r.state == TrackingState::kLost || r.state == TrackingState::kReset;
    if (marker == nullptr || r.status != Status::kOk || !lost) return r;
    ReferencePoint<S> corners[4];
    if (marker->find(frame.image, corners) != Status::kOk ||
        engine.init(marker->calibration(), params, frame, corners, 4) != Status::kOk)
      return r;
    ++*restarts;
    r.state = TrackingState::kRelocalised;
    r.pose = engine.filter().pose();
    r.features = engine.mapFeatureCount();
    r.candidates = engine.candidateCount();
    r.reloc_pairs = r.reloc_inliers = 4;
    return r;
  }
};

extern template class MarkerStart<float>;

}  // namespace didslam::tool
