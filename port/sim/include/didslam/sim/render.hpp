// Ray-casting renderer of the synthetic scene: one grey image of a Scene at
// any pose, through the camera model's distortion, with bilinear texture
// sampling and optional seeded sensor noise.
#pragma once

#include <cstdint>

#include <didslam/build_config.hpp>
#include <didslam/camera_model.hpp>
#include <didslam/image.hpp>
#include <didslam/pose.hpp>
#include <didslam/sim/scene.hpp>
#include <didslam/status.hpp>

namespace didslam::sim {

/// The largest image the renderer accepts: the core's own maximum frame.
constexpr int kMaxRenderWidth = DIDSLAM_MAX_IMAGE_WIDTH;
constexpr int kMaxRenderHeight = DIDSLAM_MAX_IMAGE_HEIGHT;

struct RenderOptions {
  /// Sensor noise, grey levels (standard deviation of a near-Gaussian: the sum
  /// of four uniforms); 0 renders the exact image.
  float noise_sigma = 0.0f;
  /// The noise field is a pure function of (noise_seed, frame_index, pixel),
  /// so rendering the same frame twice gives the same image.
  std::uint64_t noise_seed = 0;
  std::uint32_t frame_index = 0;
};

/// Renders `scene` in state `frame` from pose T_WC into `out`, whose width
/// and height must equal the intrinsics'. Each pixel centre (u, v) is
/// unprojected through the distortion (Newton's method in float, warm-started
/// from the neighbouring pixel, to 1e-3 px), the ray is cast into the scene
/// and the surface texture sampled bilinearly at the hit; the grey level is
/// rounded to 8 bits. Cost per pixel: a few hundred flops; no memory besides
/// `out`, no heap.
///
/// kInvalidArgument: `out` is invalid, its size is not the intrinsics' size,
/// or larger than kMaxRenderWidth x kMaxRenderHeight, or the intrinsics are
/// invalid (CameraModel::init fails). kNonFinite: a NaN/Inf in the pose.
/// kNotConverged: the distortion could not be inverted at some pixels (it
/// folds over there); those pixels are 0, the others are rendered.
/// kBehindCamera is never returned; a pixel whose ray leaves the room (the
/// camera is outside it) is 0.
Status renderImage(const Scene& scene, const SceneFrame& frame, const CameraIntrinsics<double>& intrinsics,
                   const Pose<double>& T_WC, const MutableGreyImageView& out,
                   const RenderOptions& options = RenderOptions{});

}  // namespace didslam::sim
