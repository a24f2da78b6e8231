// Config: every capacity of a didslam build in one type (SPEC §11, STYLE 5).
#pragma once

#include <didslam/build_config.hpp>
#include <didslam/state_layout.hpp>

namespace didslam {

/// The compile-time bounds of one configuration. `ScalarT` is float or
/// double; every capacity comes from the generated <didslam/build_config.hpp>,
/// so it is fixed when the library is built (rebuild with -DDIDSLAM_MAX_FEATURES=…
/// to change it). Both scalars are compiled into the library.
template <typename ScalarT>
struct BasicConfig {
  using Scalar = ScalarT;
  /// N_max: features the EKF state holds at most.
  static constexpr int kMaxFeatures = DIDSLAM_MAX_FEATURES;
  /// M_max: matched pairs one batch-validation call takes at most.
  static constexpr int kMaxPairs = DIDSLAM_MAX_PAIRS;
  /// DI-D candidates tracked at once (SPEC §7).
  static constexpr int kMaxCandidates = DIDSLAM_MAX_CANDIDATES;
  /// World points the relocalisation map keeps for a lost engine (SPEC §10).
  static constexpr int kMaxRelocPoints = DIDSLAM_MAX_RELOC_POINTS;
  static constexpr int kMaxImageWidth = DIDSLAM_MAX_IMAGE_WIDTH;
  static constexpr int kMaxImageHeight = DIDSLAM_MAX_IMAGE_HEIGHT;
  /// Odd side P of the stored feature patch, pixels (SPEC §4).
  static constexpr int kPatchSize = DIDSLAM_PATCH_SIZE;
  /// Features keep a PatchSource to be matched rolled (SPEC §4); off, the
  /// stored patch is always matched as it is and the bytes are saved.
  static constexpr bool kRolledPatches = DIDSLAM_ROLLED_PATCHES != 0;
  /// The policies for fast real motion (beyond the paper; EngineParams):
  /// detection and promotion by the image motion field (CandidateStore),
  /// the widened search (widen_match_fraction) and the process noise that
  /// adapts (noise_memory). Off, the engine runs the paper's policies
  /// whatever those parameters say, and ~4 KB of code are not linked.
  static constexpr bool kFastMotion = DIDSLAM_FAST_MOTION != 0;

  // Derived sizes.
  /// Largest state dimension 13 + 6 N_max (SPEC §1).
  static constexpr int kMaxStateDim = StateLayout::dim(kMaxFeatures);
  /// Each feature gives at most one 2-D measurement a frame.
  static constexpr int kMaxMeasurements = kMaxFeatures;
  static constexpr int kMaxMeasurementRows = 2 * kMaxMeasurements;

  static_assert(sizeof(Scalar) == 4 || sizeof(Scalar) == 8, "Scalar is float or double");
  static_assert(kMaxFeatures >= 1 && kMaxFeatures <= 256, "N_max in 1..256");
  static_assert(kMaxPairs >= 1 && kMaxPairs <= 128, "M_max in 1..128");
  static_assert(kMaxCandidates >= 0, "candidate capacity is not negative");
  static_assert(kMaxRelocPoints >= 0 && kMaxRelocPoints <= 256,
                "relocalisation map capacity in 0..256");
  static_assert(kPatchSize >= 3 && kPatchSize % 2 == 1, "patch side is odd and at least 3");
  static_assert(kMaxImageWidth >= kPatchSize && kMaxImageHeight >= kPatchSize,
                "an image holds at least one patch");
};

using ConfigF = BasicConfig<float>;
using ConfigD = BasicConfig<double>;
/// The configuration selected at build time (DIDSLAM_DEFAULT_SCALAR).
using Config = BasicConfig<DIDSLAM_DEFAULT_SCALAR>;

}  // namespace didslam
