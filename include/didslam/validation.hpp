// Batch validation of a frame's data association (SPEC §5, paper Section 3):
// HOHCT (Algorithm 8, Eq. 15–16), JCBB (Neira & Tardós 2001, Eq. 17), 1-point
// RANSAC (Civera et al. 2010) in its linearised form, and the
// individual-compatibility and no-validation baselines.
//
// Input of every method: m matched pairs, the joint innovation g = z - h
// (2m values, pair j at rows 2j, 2j+1) and the joint innovation covariance
// S = H P H^T + R (2m x 2m, dense, only its lower triangle is read). A
// hypothesis is a subset K of the pairs; D²_K = g_K^T S_KK^-1 g_K (Eq. 15);
// K is jointly compatible when D²_K <= chi2(2|K|, tau). The empty set is
// jointly compatible (D² = 0 = chi2(0)).
#pragma once

#include <didslam/config.hpp>
#include <didslam/status.hpp>
#include <didslam/types.hpp>

#include <cstdint>

namespace didslam {

enum class ValidationMethod : std::uint8_t {
  kNone,        ///< accept every pair
  kIndividual,  ///< each pair alone against chi2(2, tau)
  kHohct,       ///< Highest Order Hypothesis Compatibility Test (Algorithm 8)
  kJcbb,        ///< Joint Compatibility Branch and Bound
  kOnePointRansac,  ///< 1-point RANSAC with rescue (Civera et al. 2010), linearised
};

/// "none", "ic", "hohct", "jcbb", "onepoint" (static strings).
const char* toString(ValidationMethod method);

/// Bounds and confidence of the validators. Plain values; checked by
/// BatchValidator::configure().
struct ValidationOptions {
  /// tau, the chi-square confidence level, in (0, 1).
  double confidence = 0.95;
  /// r_max: HOHCT searches the levels r = 1 .. r_max exactly (0..kMaxRejectDepth);
  /// past it, greedy removal (flagged).
  int max_rejected = 3;
  /// HOHCT: hypotheses (D² evaluations) allowed for the exact levels. A level
  /// is only started when all its C(m, r) hypotheses fit; otherwise greedy
  /// removal (flagged). >= 1.
  std::int64_t hypothesis_budget = 100000;
  /// JCBB: interpretation-tree nodes allowed; at the limit it returns the best
  /// jointly compatible hypothesis found so far (flagged). >= 1.
  std::int64_t node_budget = 100000;
  /// 1-point RANSAC: a pair supports the hypothesis of pair i when its
  /// residual after the partial update with pair i alone,
  /// |g_j - S_ji S_ii^-1 g_i|, is at most this many pixels (> 0). Supporters
  /// are accepted untested, the rest face a chi-square rescue. Default 3 px,
  /// three times the engine's default sigma_px: under a right hypothesis an
  /// inlier's residual keeps at least the noise R = sigma_px² I, and falls
  /// within 3 sigma_px with probability 1 - exp(-4.5) = 98.9 %; a wider gate
  /// lets outliers in untested (see onepoint_ransac.cpp for the measured
  /// trade-off). Scale it with sigma_px. Float, as one_point_success: they
  /// are read on every call, and on a single-precision FPU double is software.
  float one_point_threshold_px = 3.0f;
  /// 1-point RANSAC: the probability p that at least one hypothesis is drawn
  /// from an inlier, in (0, 1]; n_hyp = log(1 - p) / log(1 - epsilon) with
  /// epsilon the best support ratio so far (1: every individually compatible
  /// pair is tried, up to one_point_max_hypotheses).
  float one_point_success = 0.99f;
  /// 1-point RANSAC: hypotheses allowed (>= 1); at the cap it keeps its best
  /// so far (flagged). Never more than the individually compatible pairs.
  int one_point_max_hypotheses = 100;
  /// 1-point RANSAC: seed of its generator, applied afresh on every call, so
  /// the same problem always gets the same answer.
  std::uint64_t one_point_seed = 0x1f0e5eedULL;
};

/// Deepest exact HOHCT level supported (the bound of options.max_rejected).
inline constexpr int kMaxRejectDepth = 16;

/// What one validation call decided and what it cost.
template <typename S>
struct ValidationResult {
  ValidationMethod method = ValidationMethod::kNone;
  int m = 0;             ///< pairs in the problem
  int r = 0;             ///< pairs rejected (m - accepted)
  S d2 = S(0);           ///< D² of the accepted set (Eq. 15)
  /// The gate applied: chi2(2(m - r), tau) for HOHCT, JCBB and none (none
  /// applies nothing; it reports the gate the full set would face), chi2(2,
  /// tau) for individual compatibility and for 1-point RANSAC (its rescue).
  S threshold = S(0);
  /// HOHCT: hypotheses decided, the full set included, so an exact answer at
  /// level r costs 1 + sum_{i<=r} C(m, i) (Eq. 16 + 1), plus one per pair
  /// tried by greedy removal; a hypothesis is decided when its D² is computed
  /// or, at level 1, bounded above the level's best (at levels >= 2 a
  /// numerically singular hypothesis is not counted). JCBB: interpretation-tree
  /// nodes visited, root included. IC: m. 1-point RANSAC: hypotheses drawn.
  /// None: 0.
  std::int64_t evaluated = 0;
  /// Complete hypotheses whose D² was computed: HOHCT the level hypotheses
  /// (Eq. 16 counts them all; level 1 computes only those its bound cannot
  /// rule out), JCBB the leaves of the interpretation tree (Eq. 17); 0 for
  /// the other methods.
  std::int64_t leaves = 0;
  /// A bound (r_max, a hypothesis or node budget) cut the exact search short:
  /// HOHCT then answered by greedy removal, JCBB with its best so far. The
  /// accepted set is jointly compatible either way. 1-point RANSAC: the
  /// hypothesis cap stopped it before the adaptive count was reached (its
  /// accepted set is not guaranteed jointly compatible in any case).
  bool budget_hit = false;
};

namespace validation {

/// Scratch a validator works in: views over storage its owner holds (a
/// BatchValidator). Sized for `capacity` pairs.
template <typename S>
struct Workspace {
  int capacity = 0;            ///< M: pairs the storage is sized for
  S* matrix = nullptr;         ///< (2M)^2: factor, inverse, information matrix
  S* vec_a = nullptr;           ///< 2M (HOHCT: y, then w by component in two halves)
  S* vec_b = nullptr;           ///< 2M
  S* vec_c = nullptr;           ///< 2M
  S* vec_d = nullptr;           ///< 2M
  S* pair_blocks = nullptr;     ///< 3M: per-pair 2x2 blocks (HOHCT: 00, 10, 11 at 0, M, 2M)
  S* depth_factor = nullptr;    ///< (2 kMaxRejectDepth)^2: HOHCT level factor
  S* depth_vec = nullptr;       ///< 2 kMaxRejectDepth + 2
  S* depth_d2 = nullptr;        ///< kMaxRejectDepth + 1
  S* node_d2 = nullptr;         ///< M + 1: JCBB D² per depth
  int* index = nullptr;        ///< M + 1
  int* node_count = nullptr;    ///< M + 1: JCBB accepted count per depth
  int* best_index = nullptr;    ///< M + 1
  std::uint8_t* stage = nullptr;  ///< M + 1
};

/// One problem: m pairs, g (2m) and S (2m x 2m, lower triangle read).
template <typename S>
struct Problem {
  int m = 0;
  const S* g = nullptr;
  ConstMatrixView<S> S_joint;
};

/// The five methods over views; `thresholds[d]` = chi2(d, tau) for
/// d = 0 .. 2 * ws.capacity. `accepted` receives m flags (1 = accepted).
/// kInvalidArgument (shape), kCapacityExceeded (m > ws.capacity), kNonFinite,
/// kNotPositiveDefinite (S or a sub-block of it fails its factorisation); on
/// an error `accepted` and `result` are unspecified. S_joint and g must not
/// overlap the workspace (HOHCT reads S_joint again after factoring it in
/// ws.matrix).
template <typename S>
[[nodiscard]] Status validateHohct(const Problem<S>& problem, const ValidationOptions& options,
                                   const S* thresholds, const Workspace<S>& ws,
                                   std::uint8_t* accepted, ValidationResult<S>* result);
template <typename S>
[[nodiscard]] Status validateJcbb(const Problem<S>& problem, const ValidationOptions& options,
                                  const S* thresholds, const Workspace<S>& ws,
                                  std::uint8_t* accepted, ValidationResult<S>* result);
/// 1-point RANSAC: kNotPositiveDefinite when a diagonal block S_jj, S_AA of
/// the low-innovation inliers A, or a conditional S_j|A fails its
/// factorisation; like individual compatibility it does not factor the
/// whole S, so it need not detect every indefinite S.
template <typename S>
[[nodiscard]] Status validateOnePointRansac(const Problem<S>& problem,
                                            const ValidationOptions& options, const S* thresholds,
                                            const Workspace<S>& ws, std::uint8_t* accepted,
                                            ValidationResult<S>* result);
template <typename S>
[[nodiscard]] Status validateIndividual(const Problem<S>& problem, const S* thresholds,
                                        const Workspace<S>& ws, std::uint8_t* accepted,
                                        ValidationResult<S>* result);
template <typename S>
[[nodiscard]] Status validateNone(const Problem<S>& problem, const S* thresholds,
                                  const Workspace<S>& ws, std::uint8_t* accepted,
                                  ValidationResult<S>* result);

/// D² of the pairs flagged in `mask` (m flags), by a Cholesky factorisation
/// of S restricted to them in ws.matrix (Eq. 15, directly). Used for the
/// reported D² of the baselines and by tests as the direct reference.
template <typename S>
[[nodiscard]] Status subsetD2(const Problem<S>& problem, const std::uint8_t* mask,
                              const Workspace<S>& ws, S* d2);

/// Shape and finiteness checks shared by the methods.
template <typename S>
[[nodiscard]] Status checkProblem(const Problem<S>& problem, int capacity);

/// thresholds[d] = chi2(d, confidence) for d = 0 .. maxDof (thresholds[0] = 0).
template <typename S>
[[nodiscard]] Status fillThresholds(double confidence, int maxDof, S* thresholds);

}  // namespace validation

/// The validators with their scratch, sized for MaxPairs pairs: by default
/// ConfigT::kMaxPairs (M_max, the capacity of a standalone validator such as
/// `didslam validate`'s); the engine's is sized by the pairs it can hand over,
/// ConfigT::kMaxMeasurements (one per feature, N_max). Invariant: thresholds_
/// always hold chi2(d, options().confidence) for d = 0 .. 2 MaxPairs. The
/// object is large (4 MaxPairs² scalars of scratch plus small arrays: 144 KiB
/// in double, 73 KiB in float at 64 pairs, as didslam_bench_validation
/// prints): own it statically or as a member of the engine, never on the
/// stack. It allocates nothing.
///
/// OwnsMatrix = false leaves the (2 MaxPairs)² matrix — the largest part —
/// out of the object: each validate() call is then lent one (the engine
/// lends its filter's P H^T scratch, Filter::lendScratchDuringInnovation).
template <typename ConfigT, int MaxPairs = ConfigT::kMaxPairs, bool OwnsMatrix = true>
class BatchValidator {
 public:
  using Scalar = typename ConfigT::Scalar;
  static constexpr int kMaxPairs = MaxPairs;
  static constexpr int kRows = 2 * kMaxPairs;
  static constexpr bool kOwnsMatrix = OwnsMatrix;
  /// Scalars of the matrix a validator without its own must be lent for m
  /// pairs: (2m)², every method's largest.
  static constexpr int matrixScalars(int m) { return 4 * m * m; }
  static_assert(kMaxPairs >= 1 && kMaxPairs <= 128, "pair capacity in 1..128");

  /// Default options (tau = 0.95, r_max = 3).
  BatchValidator();

  /// Replace the options and recompute the thresholds. kInvalidArgument (and
  /// nothing changed) for a confidence outside (0, 1), r_max outside
  /// 0..kMaxRejectDepth, a budget below 1, or a 1-point RANSAC threshold not
  /// > 0, success probability outside (0, 1) or hypothesis cap below 1.
  [[nodiscard]] Status configure(const ValidationOptions& options);
  const ValidationOptions& options() const { return options_; }
  /// chi2(dof, tau), dof in 0 .. 2 M_max.
  Scalar threshold(int dof) const { return thresholds_[dof]; }

  /// Validate m pairs: S_joint is 2m x 2m (lower triangle read), g has 2m
  /// values, accepted receives m flags. Errors as validation::validateHohct.
  /// kInvalidArgument from a validator without its own matrix (use the
  /// overload below).
  [[nodiscard]] Status validate(ValidationMethod method, ConstMatrixView<Scalar> S_joint,
                                const Scalar* g, std::uint8_t* accepted,
                                ValidationResult<Scalar>* result);
  /// The same in a lent matrix of matrixScalars(m) scalars for the m =
  /// S_joint.rows / 2 pairs (its contents are overwritten); kInvalidArgument
  /// for a null one.
  [[nodiscard]] Status validate(ValidationMethod method, ConstMatrixView<Scalar> S_joint,
                                const Scalar* g, std::uint8_t* accepted,
                                ValidationResult<Scalar>* result, Scalar* matrix);

 private:
  validation::Workspace<Scalar> workspace(Scalar* matrix);

  ValidationOptions options_;
  Scalar thresholds_[kRows + 1] = {};  // zero until configure() fills them
  Scalar matrix_[OwnsMatrix ? kRows * kRows : 1];
  Scalar vec_a_[kRows];
  Scalar vec_b_[kRows];
  Scalar vec_c_[kRows];
  Scalar vec_d_[kRows];
  Scalar pair_blocks_[3 * kMaxPairs];
  Scalar depth_factor_[4 * kMaxRejectDepth * kMaxRejectDepth];
  Scalar depth_vec_[2 * kMaxRejectDepth + 2];
  Scalar depth_d2_[kMaxRejectDepth + 1];
  Scalar node_d2_[kMaxPairs + 1];
  int index_[kMaxPairs + 1];
  int node_count_[kMaxPairs + 1];
  int best_index_[kMaxPairs + 1];
  std::uint8_t stage_[kMaxPairs + 1];
};

extern template class BatchValidator<ConfigF>;
extern template class BatchValidator<ConfigD>;
// The engine's validators (one pair per feature), when their capacity is not
// already M_max's.
#if DIDSLAM_MAX_PAIRS != DIDSLAM_MAX_FEATURES
extern template class BatchValidator<ConfigF, ConfigF::kMaxMeasurements>;
extern template class BatchValidator<ConfigD, ConfigD::kMaxMeasurements>;
#endif
extern template class BatchValidator<ConfigF, ConfigF::kMaxMeasurements, false>;
extern template class BatchValidator<ConfigD, ConfigD::kMaxMeasurements, false>;

}  // namespace didslam
