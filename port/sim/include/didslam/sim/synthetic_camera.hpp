// SyntheticCamera: the simulation port (SPEC §12) — a CameraPort that renders
// the textured room (scene.hpp) along a known trajectory (trajectory.hpp)
// into a buffer the caller owns, with exact ground truth and the marker's
// four corners as reference points (SPEC §9).
//
// No heap, no files: on a microcontroller the firmware hands it a static
// frame buffer. Frame k is rendered when acquired, at time k / fps.
#pragma once

#include <cstddef>
#include <cstdint>

#include <didslam/camera_model.hpp>
#include <didslam/camera_port.hpp>
#include <didslam/pose.hpp>
#include <didslam/sim/render.hpp>
#include <didslam/sim/scene.hpp>
#include <didslam/sim/trajectory.hpp>

namespace didslam::sim {

struct SyntheticCameraConfig {
  int width = 424;          ///< pixels (the paper's 424x240)
  int height = 240;         ///< pixels
  double fps = 15.0;        ///< frames per second, as the paper
  int frame_count = 600;    ///< frames before kEndOfStream
  TrajectoryKind trajectory = TrajectoryKind::kRail;
  /// A rotation jump on top of the trajectory (trajectory.hpp); off by
  /// default. The ground truth includes it.
  TrajectoryShake shake{};
  SceneSwitches switches{};  ///< all off by default
  std::uint64_t seed = 1;    ///< textures, switches' randomness and sensor noise
  double noise_sigma = 0.0;  ///< grey levels; 0 = exact images
  /// Calibration. width == 0 (the default): defaultIntrinsics(width, height).
  /// Otherwise its size must equal the configured one.
  CameraIntrinsics<double> intrinsics{};
};

/// The default calibration for a size: the paper's field of view
/// (f = 320 px at 424 px wide, about 67 x 41 degrees), principal point at the
/// centre, mild barrel distortion k1 = -0.1 so the camera model's distortion
/// is exercised.
CameraIntrinsics<double> defaultIntrinsics(int width, int height);

/// The call order and its statuses are CameraPort's (camera_port.hpp). Sim
/// specifics:
/// - open(): kInvalidArgument for a null buffer or a bad config (size not in
///   1..kMaxRender*, fps <= 0, frame_count < 1, invalid intrinsics or of
///   another size, noise_sigma < 0 or NaN, intrinsics whose distortion cannot
///   be inverted at the image corners, a shake of more than 180 degrees, a
///   non-finite one or one with frames < 0); kUnsupportedFormat when the buffer is
///   smaller than width x height. open() rewinds to frame 0.
/// - configure(): a request of 0 keeps the configured value; another size is
///   granted when the buffer holds it and the calibration is the default one
///   (it is recomputed for the size), else kUnsupportedFormat; any fps > 0 is
///   granted.
/// - acquire(): renders the next frame into the buffer (stride = width) and
///   returns kOk, or kEndOfStream after frame_count frames; never kTimeout
///   (timeout_ms is ignored). Time stamps are exactly round(k * 1e9 / fps)
///   ns, sequence = k.
/// - start() after stop() continues with the next frame, as a paused camera
///   would.
class SyntheticCamera final : public CameraPort {
 public:
  /// Keeps the config and the buffer (which must outlive the camera);
  /// validation happens in open().
  SyntheticCamera(const SyntheticCameraConfig& config, std::uint8_t* buffer, std::size_t capacity_bytes);
  ~SyntheticCamera() = default;

  /// The calibration of the frames delivered (after open/configure; before,
  /// the configured one).
  const CameraIntrinsics<double>& intrinsics() const { return intrinsics_; }
  /// Writes min(4, max) reference points — the marker's outer corners
  /// (Scene::markerCorners order) with their distorted pixels in frame 0 —
  /// and returns how many; 0 when the intrinsics are invalid (before a
  /// successful open) or a corner does not project into the image.
  int referencePoints(ReferencePoint<double>* out, int max) const;
  /// T_WC of frame `index`; kNotFound when index is not in [0, frame_count).
  Status groundTruth(int index, Pose<double>* T_WC) const;
  /// Time stamp of frame `index`, nanoseconds (any index >= 0).
  std::int64_t frameTime(int index) const;
  int frameCount() const { return config_.frame_count; }
  const Scene& scene() const { return scene_; }
  /// Frames delivered since open().
  int framesDelivered() const { return next_frame_; }

 private:
  Status doOpen() override;
  Status doConfigure(const CameraRequest& request, CameraFormat* granted) override;
  Status doStart() override;
  Status doAcquire(int timeout_ms, Frame* frame) override;
  Status doRelease() override;
  Status doStop() override;
  void doClose() override;

  SyntheticCameraConfig config_;
  std::uint8_t* buffer_;
  std::size_t capacity_bytes_;
  Scene scene_;
  CameraIntrinsics<double> intrinsics_;
  double fps_;
  int next_frame_ = 0;
};

}  // namespace didslam::sim
