// solvePnP: the metric start's pose (SPEC §9). Input checks, the choice of
// initial pose (homography for a planar set, EPnP otherwise), refinement,
// and the verdict on the reprojection RMS.
#include <didslam/pnp.hpp>
#include <didslam/rotation.hpp>

#include <Eigen/Eigenvalues>

#include <cmath>

#include "pnp/pnp_detail.hpp"

namespace didslam {
namespace pnp {

template <typename S>
PrincipalAxes<S> principalAxes(const ReferencePoint<S>* points, int n) {
  PrincipalAxes<S> out;
  for (int j = 0; j < n; ++j) out.centroid += points[j].X_W;
  out.centroid /= S(n);
  Mat3<S> C = Mat3<S>::Zero();
  for (int j = 0; j < n; ++j) {
    const Vec3<S> d = points[j].X_W - out.centroid;
    C.noalias() += d.lazyProduct(d.transpose());
  }
  C /= S(n);
  const Eigen::SelfAdjointEigenSolver<Mat3<S>> es(C);
  // Eigen sorts ascending; the axes are wanted descending and right-handed.
  for (int k = 0; k < 3; ++k) {
    const S var = es.eigenvalues()(2 - k);
    out.variances(k) = var > S(0) ? var : S(0);
  }
  out.axes.col(0) = es.eigenvectors().col(2);
  out.axes.col(1) = es.eigenvectors().col(1);
  out.axes.col(2) = out.axes.col(0).cross(out.axes.col(1));
  return out;
}

template PrincipalAxes<float> principalAxes<float>(const ReferencePoint<float>*, int);
template PrincipalAxes<double> principalAxes<double>(const ReferencePoint<double>*, int);

}  // namespace pnp

namespace {

// Two reference points closer than this fraction of the set's RMS extent are
// one point entered twice: it adds no constraint and, with different
// pixels, contradicts itself.
template <typename S> constexpr S kCoincidentRatio = S(1e-4);
// Points within this fraction of the extent of a line (RMS spread along the
// second axis) leave the rotation about that line undetermined.
template <typename S> constexpr S kCollinearRatio = S(1e-3);

template <typename S>
bool validParams(const PnPParams<S>& p) {
  return std::isfinite(p.max_rms_px) && p.max_rms_px > S(0) && p.max_iterations >= 1 &&
         std::isfinite(p.planar_ratio) && p.planar_ratio >= S(0) && p.planar_ratio < S(1);
}

}  // namespace

template <typename S>
Status solvePnP(const CameraModel<S>& camera, const ReferencePoint<S>* points, int n,
                const PnPParams<S>& params, PnPResult<S>* out) {
  if (!points || !out || n < kPnPMinPoints || n > kPnPMaxPoints || !camera.valid() ||
      !validParams(params))
    return Status::kInvalidArgument;
  for (int j = 0; j < n; ++j)
    if (!points[j].X_W.allFinite() || !points[j].uv.allFinite()) return Status::kNonFinite;
  for (int j = 0; j < n; ++j)
    if (!camera.inImage(points[j].uv, S(0))) return Status::kOutsideImage;

  // Degeneracy of the world points alone, before any pixel is used.
  const pnp::PrincipalAxes<S> axes = pnp::principalAxes(points, n);
  const S extent2 = axes.variances(0);
  if (!(extent2 > S(0))) return Status::kDegenerate;  // all points coincide
  const S min_d2 = kCoincidentRatio<S> * kCoincidentRatio<S> * extent2;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if ((points[i].X_W - points[j].X_W).squaredNorm() <= min_d2) return Status::kDegenerate;
  if (axes.variances(1) <= kCollinearRatio<S> * kCollinearRatio<S> * extent2)
    return Status::kDegenerate;
  const bool planar = axes.variances(2) <= params.planar_ratio * params.planar_ratio * extent2;

  // Normalised undistorted coordinates for the initial pose. A pixel inside
  // the image where the distortion cannot be inverted lies outside the
  // region the calibration models.
  Vec2<S> xn[kPnPMaxPoints];
  for (int j = 0; j < n; ++j)
    if (camera.unproject(points[j].uv, xn[j], nullptr) != Status::kOk)
      return Status::kOutsideImage;

  pnp::Starts<S> starts;
  Status start_status = Status::kOk;
  if (planar) {
    const Status start = pnp::homographyPose(points, xn, n, axes, &starts);
    if (start != Status::kOk) return start;
  } else {
    start_status = pnp::epnpPose(points, xn, n, axes, &starts);
    const Status start = start_status;
    // EPnP's linearisations are rough at n = 4-5 (at n = 4 the null space of
    // M is exactly the 4 ray depths and noise leaves only the distance
    // constraints to fix them), and with noise they can find only depths of
    // mixed sign. The planar-style start — the homography of the points
    // projected on their best-fit plane, and its flip — is then added: it is
    // rough for a thick set but lies in the refinement's basin often enough
    // that, with the EPnP starts, one of them reaches the optimum.
    if (n <= 5 || start != Status::kOk) (void)pnp::homographyPose(points, xn, n, axes, &starts);
    if (starts.count == 0) return Status::kDegenerate;
  }

  // Refine from every start and keep the least RMS (ties: the first, so the
  // choice is deterministic). A start that refines to a degenerate pose is
  // skipped; if all do, that is the answer.
  pnp::PoseCW<S> pose;
  S rms_px = S(0);
  int iterations = 0;
  bool found = false;
  for (int k = 0; k < starts.count; ++k) {
    pnp::PoseCW<S> candidate = starts.pose[k];
    S candidate_rms = S(0);
    int candidate_iterations = 0;
    if (pnp::refinePose(camera, points, n, params.max_iterations, &candidate, &candidate_rms,
                        &candidate_iterations) != Status::kOk)
      continue;
    if (!found || candidate_rms < rms_px) {
      pose = candidate;
      rms_px = candidate_rms;
      iterations = candidate_iterations;
      found = true;
    }
  }
  if (!found) return Status::kDegenerate;
  // EPnP found only poses with every point behind the camera and no start
  // refined to an acceptable fit in front: the pixels fit a mirrored scene.
  // (Alone, "all behind" is not decisive: at n = 4 with noise EPnP can also
  // find the mirror-image tetrahedron, which the other starts then correct.)
  if (start_status == Status::kDegenerate && !(rms_px <= params.max_rms_px))
    return Status::kDegenerate;

  // T_WC from the world-to-camera pose: R_WC = R_CW^T, r_WC = -R_CW^T t_C.
  const Mat3<S> R_CW = rotationMatrix(pose.q_CW);
  PnPResult<S> result;
  result.T_WC.q_WC = Quat<S>(pose.q_CW(0), -pose.q_CW(1), -pose.q_CW(2), -pose.q_CW(3));
  result.T_WC.r_WC = -R_CW.transpose().lazyProduct(pose.t_C);
  result.rms_px = rms_px;
  result.iterations = iterations;
  result.planar = planar;
  if (!result.T_WC.r_WC.allFinite() || !std::isfinite(rms_px)) return Status::kNonFinite;
  *out = result;
  return rms_px <= params.max_rms_px ? Status::kOk : Status::kNotConverged;
}

template Status solvePnP<float>(const CameraModel<float>&, const ReferencePoint<float>*, int,
                                const PnPParams<float>&, PnPResult<float>*);
template Status solvePnP<double>(const CameraModel<double>&, const ReferencePoint<double>*, int,
                                 const PnPParams<double>&, PnPResult<double>*);

}  // namespace didslam
