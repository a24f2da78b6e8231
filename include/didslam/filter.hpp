// Filter: the EKF over the camera and inverse-depth features (SPEC §1–3, §6, §8).
#pragma once

#include <cstddef>
#include <cstdint>

#include <didslam/camera_model.hpp>
#include <didslam/config.hpp>
#include <didslam/measurement_model.hpp>
#include <didslam/motion_model.hpp>
#include <didslam/pose.hpp>
#include <didslam/state_layout.hpp>
#include <didslam/status.hpp>
#include <didslam/types.hpp>

namespace didslam {

/// One matched feature for the batch update: the measured pixel z, the
/// predicted pixel h and the non-zero blocks of H_i, as
/// Filter::predictMeasurement fills them, and the pixel noise.
/// The aligned Jacobian blocks come first and the slot last, so no padding
/// falls between the members (144 B in float, not 160).
template <typename S>
struct Measurement {
  FeatureJacobian<S> J{};               ///< H_i's non-zero blocks
  Vec2<S> z = Vec2<S>::Zero();          ///< measured pixel
  Vec2<S> h = Vec2<S>::Zero();          ///< predicted pixel
  Vec2<S> sigma_px = Vec2<S>::Ones();   ///< R_uv = diag(sigma_u², sigma_v²)
  int feature = -1;                     ///< slot of y_i in the state
};

/// The EKF of SPEC §1–§6 over a fixed-capacity state.
///
/// Invariants: x holds the camera state and featureCount() features in slots
/// 0..n-1, contiguous (SPEC §8); P is dim() x dim() and symmetric by
/// construction: only its lower triangle is stored (packed by columns); q_WC
/// has unit norm after every predict() and update(), and P carries no
/// variance along q_WC itself (the renormalisation Jacobian removes it: a unit
/// quaternion has no norm error), so P is positive definite on the tangent
/// space — in every direction but that one. All storage — x, P, the
/// gain and innovation scratch — is inside the object (sizeof(Filter) is the
/// footprint of the filter); no call allocates or puts a state-sized matrix on
/// the stack. A call that returns a status other than kOk leaves the filter as
/// it was, except where said.
template <typename ConfigT>
class Filter {
 public:
  using Config = ConfigT;
  using Scalar = typename Config::Scalar;
  using S = Scalar;
  static constexpr int kMaxFeatures = Config::kMaxFeatures;
  static constexpr int kMaxDim = Config::kMaxStateDim;
  static constexpr int kMaxMeasurements = Config::kMaxMeasurements;
  static constexpr int kMaxRows = 2 * kMaxMeasurements;

  Filter() = default;
  Filter(const Filter&) = delete;
  Filter& operator=(const Filter&) = delete;

  /// Start over with camera state x_v, covariance P_vv, and no features.
  /// kNonFinite for NaN/Inf, kInvalidArgument for a quaternion far from unit
  /// norm, kNotPositiveDefinite when P_vv is not symmetric positive definite.
  Status reset(const CameraState<S>& xv, const CameraCovariance<S>& P_vv);

  bool initialised() const { return initialised_; }
  int featureCount() const { return n_; }
  int dim() const { return StateLayout::dim(n_); }

  /// x, dim() values.
  const S* x() const { return x_; }
  /// P, dim() x dim(): its lower triangle packed by columns within kMaxDim
  /// (packedColumnBase); P()(r, c) and P()(c, r) are one element.
  ConstSymmetricView<S> P() const { return ConstSymmetricView<S>(P_, dim(), kMaxDim); }
  CameraState<S> cameraState() const;
  Pose<S> pose() const;  ///< T_WC: [r_WC, q_WC] of x_v
  CameraMotion<S> motion() const;  ///< [v_W, omega_C] of x_v
  Vec6<S> feature(int i) const;

  /// Eq. 5–7 over dt seconds: x_v' = f_v(x_v), P_vv' = F P_vv F^T + G Q G^T,
  /// P_vy' = F P_vy, P_yy unchanged — O(13² n), no dense product.
  /// kInvalidArgument for dt <= 0 or NaN dt/noise; kNonFinite if the
  /// prediction overflows.
  Status predict(S dt, const MotionNoise<S>& noise);

  /// After predict(dt, ...): P_vv += G Q_extra G^T, as if that prediction
  /// had had the impulses of `extra` besides its own (independent noises
  /// add; F and the state are unchanged, so P_vy and P_yy are too). G is
  /// taken at the state before the prediction, recovered from the one after
  /// it (v and w are unchanged by it). kInvalidArgument for dt <= 0 or a
  /// NaN; kNonFinite if the result overflows (P then unchanged).
  Status addMotionNoise(S dt, const MotionNoise<S>& extra);

  /// h_i and H_i of feature i (Eq. 8; under a rolling shutter from the pose
  /// at its row, measurement_model.hpp) into out (its z and sigma untouched).
  /// kNotFound for a bad slot; kBehindCamera, kOutsideImage (past the lens's
  /// fold), kNonFinite from the model.
  Status predictMeasurement(int i, const CameraModel<S>& camera, Measurement<S>& out) const;

  /// S_i = H_i P H_i^T + R_uv of one measurement (Eq. 10), pixels²: the
  /// ellipse of its active search. O(13²). Precondition: meas.feature is a
  /// slot in 0..n-1 (as predictMeasurement leaves it).
  Mat2<S> measurementCovariance(const Measurement<S>& meas) const;

  /// The 7x7 covariance of the pose [r_WC, q_WC] (a DI-D candidate stores it).
  Mat<S, 7, 7> poseCovariance() const;

  /// The joint innovation g = z - h (2m) and joint innovation covariance
  /// S = H P H^T + R (2m x 2m, Eq. 10) of m measurements, kept inside the
  /// filter for validation and for update(). kInvalidArgument for m outside
  /// 1..kMaxMeasurements, a bad or repeated slot, or a non-positive sigma;
  /// kNonFinite for NaN/Inf in z, h or H.
  Status computeInnovation(const Measurement<S>* meas, int m);

  /// Rows 2m of the current joint innovation (0 when there is none).
  int innovationRows() const { return rows_; }
  const S* innovation() const { return g_; }
  ConstMatrixView<S> innovationCovariance() const {
    return ConstMatrixView<S>(S_, rows_, rows_, kMaxRows);
  }

  /// The batch update (Eq. 11–14) with the measurements i of the last
  /// computeInnovation() for which accepted[i] != 0 (all when accepted is
  /// null): W = P H_A^T S_AA^-1 by Cholesky, x += W g_A, P -= W S_AA W^T,
  /// P symmetrised, q_WC renormalised with its Jacobian. It consumes the
  /// innovation. kInvalidArgument when there is no innovation or nothing is
  /// accepted; kNotPositiveDefinite when S_AA is not SPD (the update is
  /// skipped, the filter unchanged); kNonFinite when the gain is not finite
  /// (skipped, unchanged).
  Status update(const std::uint8_t* accepted);

  /// Bytes of the P H^T scratch that borrowScratch() lends.
  static constexpr std::size_t kScratchBytes = sizeof(S) * std::size_t(kMaxDim) * kMaxRows;

  /// Lends the P H^T scratch (kScratchBytes, aligned to 16) as the workspace
  /// of a stage that runs between an update() and the next
  /// computeInnovation(), such as corner detection: the filter keeps nothing
  /// in it then. Borrowing drops any pending innovation (innovationRows()
  /// becomes 0, so update() refuses until computeInnovation() runs again);
  /// the next computeInnovation() overwrites whatever the borrower left.
  void* borrowScratch() {
    rows_ = 0;
    return PHt_;
  }

  /// Lends the end of the P H^T scratch, `scalars` of it, while an
  /// innovation is pending — between computeInnovation() and update() — as
  /// the engine's validator matrix ((2m)² scalars for m pairs). The
  /// innovation (g, S) stays. P H^T's columns are kept where the lent part
  /// does not reach (all of them up to m ≈ 0.8 N_max); update() forms those
  /// it reaches again from the Jacobians computeInnovation() kept, with the
  /// same sums, so the update is the same bit for bit. Null when no
  /// innovation is pending or `scalars` is outside 0..kScratchBytes / sizeof(S).
  S* lendScratchDuringInnovation(int scalars) {
    constexpr int kTotal = kMaxDim * kMaxRows;
    if (rows_ == 0 || scalars < 0 || scalars > kTotal) return nullptr;
    first_lent_column_ = (kTotal - scalars) / kMaxDim;
    return PHt_ + (kTotal - scalars);
  }

  /// Append y_new with its full covariance: P_new,x = J P_v,: and
  /// P_new,new = J P_vv J^T + P_extra, where J = dy_new/dx_v (6x13; the new
  /// feature depends on the state only through the camera) and P_extra is
  /// the covariance of y_new's other inputs. kCapacityExceeded when N_max
  /// features are held; kNonFinite for NaN/Inf; kNotPositiveDefinite when
  /// P_extra is not SPD. On success *slot (if not null) receives its slot.
  Status addFeature(const Vec6<S>& y_new, const Mat<S, 6, 13>& J_ynew_xv,
                    const Mat6<S>& P_extra, int* slot);

  /// The same for y_new that depends on the state through the camera and
  /// one feature slot `source` too (J_src = dy_new/dy_source, 6x6): with
  /// u = [x_v, y_source] and J_u = [J_ynew_xv, J_src], P_new,x = J_u P_u,:
  /// and P_new,new = J_u P_uu J_u^T + P_extra. A DI-D feature anchored to a
  /// pose clone enters so (SPEC §7). source -1: none, as above (the one
  /// form delegates to this). kNotFound for a source not in -1..n-1; the
  /// statuses above otherwise.
  Status addFeature(const Vec6<S>& y_new, const Mat<S, 6, 13>& J_ynew_xv, int source,
                    const Mat6<S>& J_src, const Mat6<S>& P_extra, int* slot);

  /// Zero v_W and w_C, drop their correlations, and give them the variances
  /// sigma_v², sigma_w² — after a time gap or a reset, when the old velocity
  /// no longer describes the motion. kInvalidArgument for a sigma not
  /// positive and finite.
  Status resetVelocities(S sigma_v, S sigma_w);

  /// Delete feature i's 6 rows and columns of x and P; features after it
  /// move down one slot, keeping their order and values. kNotFound for a slot
  /// not in 0..n-1.
  Status removeFeature(int i);

 private:
  /// P's lower triangle: Pcol(c)[r] is P(r, c) for r >= c.
  S* Pcol(int c) { return P_ + packedColumnBase(c, kMaxDim); }
  const S* Pcol(int c) const { return P_ + packedColumnBase(c, kMaxDim); }
  /// P(r, c) for any r, c: the stored element of the lower triangle.
  S& Pat(int r, int c) { return r >= c ? Pcol(c)[r] : Pcol(r)[c]; }
  S Pat(int r, int c) const { return r >= c ? Pcol(c)[r] : Pcol(r)[c]; }
  void normaliseQuaternion();
  /// Columns 2j, 2j + 1 of P H^T (col0, col1: dim() values each) for the
  /// measurement of feature `slot` with Jacobian J.
  void formPHtColumns(const FeatureJacobian<S>& J, int slot, S* col0, S* col1) const;

  static constexpr int kPackedSize = kMaxDim * (kMaxDim + 1) / 2;

  alignas(16) S x_[kMaxDim] = {};
  alignas(16) S P_[kPackedSize] = {};  // lower triangle of P, packed by columns
  // Joint innovation of the last computeInnovation(): g, S and P H^T, sized
  // for kMaxMeasurements. update() factors S_AA in place in S's lower
  // triangle (the strict upper one keeps the mirror of S, from which a failed
  // factorisation restores it), so no second 2m x 2m matrix is held.
  alignas(16) S PHt_[kMaxDim * kMaxRows] = {};
  alignas(16) S S_[kMaxRows * kMaxRows] = {};
  S g_[kMaxRows] = {};
  // The Jacobians and slots of the pending innovation's measurements, and
  // the first column of P H^T lent since it was formed (kMaxRows: none).
  FeatureJacobian<S> innovation_J_[kMaxMeasurements] = {};
  int innovation_slot_[kMaxMeasurements] = {};
  int first_lent_column_ = kMaxRows;
  S w_[kMaxRows] = {};
  S dx_[kMaxDim] = {};
  int n_ = 0;
  int rows_ = 0;
  bool initialised_ = false;
};

extern template class Filter<ConfigF>;
extern template class Filter<ConfigD>;

}  // namespace didslam
