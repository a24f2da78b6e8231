// Relocalisation (SPEC §8a): the camera pose of a frame from the
// relocalisation map — its patches matched at the frame's corners, PnP with
// RANSAC over minimal sets on the matches, the pose accepted only when
// enough of them reproject onto it.
#pragma once

#include <cstddef>
#include <cstdint>

#include <didslam/camera_model.hpp>
#include <didslam/config.hpp>
#include <didslam/corner_detector.hpp>
#include <didslam/image.hpp>
#include <didslam/pnp.hpp>
#include <didslam/pose.hpp>
#include <didslam/relocalisation_map.hpp>
#include <didslam/status.hpp>

namespace didslam {

/// Tuning of relocalisation. Checked by paramsValid (engine_params.hpp).
template <typename S>
struct RelocalisationParams {
  /// A lost engine relocalises (false: lost after lost_frames, then the map
  /// is forgotten and mapping restarts at the last pose, as before
  /// relocalisation existed; the rule of unsupported frames still applies).
  bool enabled = true;
  /// A feature leaving the state is kept when the standard deviation of its
  /// position (sqrt of the trace) is at most this fraction of its distance
  /// from the camera. Relative, so it means the same in any scene. A pose
  /// fitted to points 20 cm off at 4 m (EuRoC) passes every image check, so
  /// only the points' own accuracy guards against it; 0.05 over 0.03 and
  /// 0.1 on the real sequences (docs/results.md, "Relocalisation").
  S max_relative_sigma = S(0.05);
  /// The least ZNCC of a point's patch at a corner for the pair to count.
  float min_zncc = 0.8f;
  /// Even attempts pair a point only with corners within this many pixels
  /// in x and in y (a square) of its projection at the last pose (poses near the last one first: the
  /// right corner among look-alikes); odd attempts with any corner.
  S near_radius_px = S(120);
  /// Minimal sets (4 pairs) an attempt solves at most; it stops early when
  /// a pose explains every pair. With the detection, the attempt's work is
  /// bounded: 26.3 M instructions on average on a textured 752x480 frame
  /// (docs/results.md).
  int ransac_iterations = 32;
  /// A pair supports a pose when it reprojects within this many pixels.
  S inlier_px = S(3);
  /// The least support of an accepted pose (>= 5: four pairs fit any pose).
  /// 8, four beyond the minimal set: at 6 a synthetic shake relocalised 1 m
  /// off in 1 of 10 seeds (docs/results.md, "Relocalisation").
  int min_inliers = 8;
  /// A pose stands only when at least this fraction of the map points it
  /// puts in the image are found where it puts them (the check of a pose by
  /// its inliers, beyond the pairs that proposed it).
  S min_verified_fraction = S(0.5);
};

/// The most corners one attempt detects and pairs with points.
inline constexpr int kRelocMaxCorners = 256;

/// What one attempt found; inliers[0 .. n_inliers) (the map points verified
/// at T_WC, at most kPnPMaxPoints, their map slots in slots[]) are valid
/// with kOk.
template <typename S>
struct RelocalisationResult {
  Pose<S> T_WC;
  S rms_px = S(0);       ///< reprojection RMS of the inliers under T_WC
  int corners = 0;       ///< corners detected in the frame
  int pairs = 0;         ///< point-corner pairs
  int hypotheses = 0;    ///< minimal sets solved
  int visible = 0;        ///< map points the last checked pose puts in the image
  int verified = 0;       ///< of those, found within ~inlier_px of their projection
  int n_inliers = 0;
  bool near_pass = false;  ///< the pairs were near the last pose (an even attempt)
  ReferencePoint<S> inliers[kPnPMaxPoints];
  int slots[kPnPMaxPoints] = {};
};

/// Bytes of relocalise()'s workspace for Config.
template <typename Config>
constexpr std::size_t relocalisationWorkspaceBytes() {
  return CornerDetector::kWorkspaceBytes + sizeof(Corner) * kRelocMaxCorners +
         std::size_t(CornerDetector::kMaxCells) +
         (2 * sizeof(int) + sizeof(float) + 2 * sizeof(typename Config::Scalar)) *
             std::size_t(Config::kMaxRelocPoints) + 96;
}

/// One relocalisation attempt on `image`: corners over the whole image (the
/// detector's score threshold, on the even rows, every cell), each point of
/// `map` paired with the corner where its patch correlates best (at least
/// params.min_zncc; a corner keeps only its best point) — on even attempts
/// only corners near its projection at `last_pose` — then RANSAC over
/// minimal sets of 4 pairs drawn best-correlated first (solvePnP; a fixed
/// sequence seeded by `attempt`, so deterministic), the best-supported pose
/// refined on its inliers, then checked against every map point it puts in
/// the image (each searched near its projection): accepted when at least
/// params.min_inliers and params.min_verified_fraction of them are found
/// there, and refined once more on those (sub-pixel).
/// `workspace` holds relocalisationWorkspaceBytes<Config>() bytes, aligned
/// to 16, that nothing else uses during the call.
///
/// kOk: out holds the pose and its inliers. kNotFound: no pose with enough
/// support (too few points, corners or pairs, or inconsistent ones): stay
/// lost. kInvalidArgument: null pointers, an invalid view, a workspace too
/// small, a detector not initialised.
template <typename Config>
Status relocalise(const CameraModel<typename Config::Scalar>& camera,
                  const CornerDetectorParams& detector_params,
                  const RelocalisationMap<Config>& map, const GreyImageView& image,
                  const Pose<typename Config::Scalar>& last_pose,
                  const RelocalisationParams<typename Config::Scalar>& params,
                  std::uint32_t attempt, void* workspace, std::size_t workspace_bytes,
                  RelocalisationResult<typename Config::Scalar>* out);

}  // namespace didslam
