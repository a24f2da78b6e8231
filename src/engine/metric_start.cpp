// SPEC §9: the initial state's covariance and the reference features.
#include <didslam/inverse_depth.hpp>
#include <didslam/metric_start.hpp>
#include <didslam/pnp.hpp>
#include <didslam/rotation.hpp>

#include <Eigen/Cholesky>

#include <cmath>

namespace didslam {

namespace {

using L = StateLayout;

// The velocities' prior: the camera starts (or restarts) at rest, unsure by
// sigma_v0 and sigma_w0, uncorrelated.
template <typename S>
void setVelocityPrior(CameraCovariance<S>& P0, const EngineParams<S>& params) {
  for (int i = 0; i < 3; ++i) {
    P0(L::kV + i, L::kV + i) = params.sigma_v0 * params.sigma_v0;
    P0(L::kW + i, L::kW + i) = params.sigma_w0 * params.sigma_w0;
  }
}

// A tiny variance along q itself, the direction renormalisation removes,
// keeps the 4x4 block of q definite.
template <typename S>
Mat<S, 4, 4> quaternionNormVariance(const Quat<S>& q, S sigma_q0) {
  return q.lazyProduct(q.transpose()) * (S(1e-3) * sigma_q0 * sigma_q0);
}

}  // namespace

template <typename S>
CameraState<S> cameraStateAtRest(const Pose<S>& pose) {
  CameraState<S> xv = CameraState<S>::Zero();
  xv.template segment<3>(L::kR) = pose.r_WC;
  xv.template segment<4>(L::kQ) = pose.q_WC;
  return xv;
}

template <typename S>
CameraCovariance<S> initialCameraCovariance(const Pose<S>& pose, const EngineParams<S>& params) {
  CameraCovariance<S> P0 = CameraCovariance<S>::Zero();
  const S sq = params.sigma_q0;
  const Mat<S, 4, 3> J_q_e = quatLeft<S>(pose.q_WC).template rightCols<3>() * S(0.5);
  P0.template block<4, 4>(L::kQ, L::kQ) =
      J_q_e.lazyProduct(J_q_e.transpose()) * (sq * sq) + quaternionNormVariance(pose.q_WC, sq);
  for (int i = 0; i < 3; ++i) P0(L::kR + i, L::kR + i) = params.sigma_r0 * params.sigma_r0;
  setVelocityPrior(P0, params);
  return (P0 + P0.transpose()) * S(0.5);
}

template <typename S>
CameraCovariance<S> resetCameraCovariance(const Quat<S>& q_WC, const Mat<S, 7, 7>& P_pose,
                                          const EngineParams<S>& params) {
  CameraCovariance<S> P0 = CameraCovariance<S>::Zero();
  P0.template topLeftCorner<7, 7>() = P_pose;
  setVelocityPrior(P0, params);
  P0.template block<4, 4>(L::kQ, L::kQ) += quaternionNormVariance(q_WC, params.sigma_q0);
  return P0;
}

template <typename S>
Status solvedCameraCovariance(const CameraModel<S>& camera, const Pose<S>& pose,
                              const ReferencePoint<S>* points, const S* sigma_m, int n,
                              const EngineParams<S>& params, CameraCovariance<S>* P0) {
  // p_C = R^T (X - r); under r + dr and R exp([dtheta]x):
  // dp_C = -R^T dr + [p_C]x dtheta.
  const Mat3<S> R_CW = rotationMatrix<S>(pose.q_WC).transpose();
  Mat6<S> info = Mat6<S>::Zero();
  for (int j = 0; j < n; ++j) {
    const Vec3<S> p_C = R_CW * (points[j].X_W - pose.r_WC);
    Vec2<S> uv;
    Mat<S, 2, 3> J_p;
    if (!(p_C(2) > S(0)) || camera.project(p_C, uv, &J_p) != Status::kOk)
      return Status::kOutsideImage;
    Mat3<S> cross;
    cross << S(0), -p_C(2), p_C(1), p_C(2), S(0), -p_C(0), -p_C(1), p_C(0), S(0);
    Mat<S, 2, 6> J;
    J.template leftCols<3>() = -J_p * R_CW;
    J.template rightCols<3>() = J_p * cross;
    // The point's error seen from here: R_CW (sigma_m² I) R_CW^T = sigma_m² I in C.
    const Mat2<S> cov = Mat2<S>::Identity() * (params.sigma_px * params.sigma_px) +
                        J_p * J_p.transpose() * (sigma_m[j] * sigma_m[j]);
    const S det = cov(0, 0) * cov(1, 1) - cov(0, 1) * cov(1, 0);  // > 0: sigma_px > 0
    Mat2<S> W;
    W << cov(1, 1) / det, -cov(0, 1) / det, -cov(1, 0) / det, cov(0, 0) / det;
    info += J.transpose() * W * J;
  }
  const Eigen::LLT<Mat6<S>> llt(info);
  if (llt.info() != Eigen::Success) return Status::kDegenerate;
  Mat6<S> cov;
  for (int c = 0; c < 6; ++c) cov.col(c) = llt.solve(Vec6<S>::Unit(c));  // vector solves: no blocking
  if (!cov.allFinite()) return Status::kDegenerate;
  const Mat<S, 4, 3> J_q_e = quatLeft<S>(pose.q_WC).template rightCols<3>() * S(0.5);
  CameraCovariance<S> P = CameraCovariance<S>::Zero();
  Mat3<S> rr = cov.template topLeftCorner<3, 3>();
  Mat3<S> ee = cov.template bottomRightCorner<3, 3>();
  for (int i = 0; i < 3; ++i) {
    rr(i, i) += params.sigma_r0 * params.sigma_r0;
    ee(i, i) += params.sigma_q0 * params.sigma_q0;
  }
  P.template block<3, 3>(L::kR, L::kR) = rr;
  P.template block<3, 4>(L::kR, L::kQ) = cov.template topRightCorner<3, 3>() * J_q_e.transpose();
  P.template block<4, 3>(L::kQ, L::kR) = P.template block<3, 4>(L::kR, L::kQ).transpose();
  P.template block<4, 4>(L::kQ, L::kQ) =
      J_q_e * ee * J_q_e.transpose() + quaternionNormVariance(pose.q_WC, params.sigma_q0);
  setVelocityPrior(P, params);
  *P0 = (P + P.transpose()) * S(0.5);
  return Status::kOk;
}

template <typename S>
Status referenceFeature(const Vec3<S>& r_WC, const Vec3<S>& X_W, S sigma_reference_m,
                        Vec6<S>& y, Mat<S, 6, 13>& J_y_xv, Mat6<S>& P_extra) {
  Mat<S, 6, 3> J_y_p, J_y_a;
  const Status st = euclideanToInverseDepth<S>(r_WC, X_W, y, &J_y_p, &J_y_a);
  if (st != Status::kOk) return st;
  J_y_xv.setZero();
  J_y_xv.template block<6, 3>(0, L::kR) = J_y_a;
  const S s2 = sigma_reference_m * sigma_reference_m;
  P_extra = J_y_p.lazyProduct(J_y_p.transpose()) * s2;
  // The anchor is the camera centre exactly; a small own variance keeps
  // P_extra definite (Filter::addFeature's contract) without changing the
  // geometry.
  for (int i = 0; i < 3; ++i) P_extra(L::kAnchor + i, L::kAnchor + i) += s2 * S(1e-2);
  P_extra = (P_extra + P_extra.transpose()).eval() * S(0.5);
  return Status::kOk;
}

template <typename Config>
Status addReferenceFeatures(Filter<Config>& filter, FeatureMap<Config>& map,
                            const ReferencePoint<typename Config::Scalar>* refs, int n,
                            const GreyImageView& first_image,
                            typename Config::Scalar sigma_reference_m) {
  using S = typename Config::Scalar;
  const Vec3<S> r_WC = filter.pose().r_WC;
  for (int j = 0; j < n; ++j) {
    Vec6<S> y;
    Mat<S, 6, 13> J_y_xv;
    Mat6<S> P_extra;
    Status st = referenceFeature<S>(r_WC, refs[j].X_W, sigma_reference_m, y, J_y_xv, P_extra);
    if (st != Status::kOk) return st;
    Patch patch;
    st = patch.extract(first_image, int(std::floor(double(refs[j].uv(0)) + 0.5)),
                       int(std::floor(double(refs[j].uv(1)) + 0.5)));
    if (st != Status::kOk) return st;
    st = map.add(filter, y, J_y_xv, P_extra, patch, first_image, filter.pose().q_WC, refs[j].uv, 0,
                 /*reference=*/true);
    if (st != Status::kOk) return st;
  }
  return Status::kOk;
}

template <typename Config>
Status startMetric(const CameraModel<typename Config::Scalar>& camera,
                   const EngineParams<typename Config::Scalar>& params,
                   const ReferencePoint<typename Config::Scalar>* refs, int n,
                   const GreyImageView& first_image, Filter<Config>& filter,
                   FeatureMap<Config>& map, Pose<typename Config::Scalar>* T_WC) {
  using S = typename Config::Scalar;
  // PnP's pixel residual bound follows the match noise (SPEC §9).
  PnPParams<S> pnp_params;
  pnp_params.max_rms_px = S(3) * params.sigma_px + S(1);
  PnPResult<S> pnp;
  Status st = solvePnP<S>(camera, refs, n, pnp_params, &pnp);
  if (st != Status::kOk) return st;
  st = filter.reset(cameraStateAtRest(pnp.T_WC), initialCameraCovariance<S>(pnp.T_WC, params));
  if (st != Status::kOk) return st;
  map.clear();
  st = addReferenceFeatures(filter, map, refs, n, first_image, params.sigma_reference_m);
  if (st != Status::kOk) return st;
  *T_WC = pnp.T_WC;
  return Status::kOk;
}

template Status startMetric<ConfigF>(const CameraModel<float>&, const EngineParams<float>&,
                                     const ReferencePoint<float>*, int, const GreyImageView&,
                                     Filter<ConfigF>&, FeatureMap<ConfigF>&, Pose<float>*);
template Status startMetric<ConfigD>(const CameraModel<double>&, const EngineParams<double>&,
                                     const ReferencePoint<double>*, int, const GreyImageView&,
                                     Filter<ConfigD>&, FeatureMap<ConfigD>&, Pose<double>*);

template Status addReferenceFeatures<ConfigF>(Filter<ConfigF>&, FeatureMap<ConfigF>&,
                                              const ReferencePoint<float>*, int,
                                              const GreyImageView&, float);
template Status addReferenceFeatures<ConfigD>(Filter<ConfigD>&, FeatureMap<ConfigD>&,
                                              const ReferencePoint<double>*, int,
                                              const GreyImageView&, double);

#define DIDSLAM_INSTANTIATE(S)                                                               \
  template CameraState<S> cameraStateAtRest<S>(const Pose<S>&);                              \
  template CameraCovariance<S> initialCameraCovariance<S>(const Pose<S>&,                    \
                                                          const EngineParams<S>&);           \
  template CameraCovariance<S> resetCameraCovariance<S>(const Quat<S>&, const Mat<S, 7, 7>&, \
                                                        const EngineParams<S>&);             \
  template Status referenceFeature<S>(const Vec3<S>&, const Vec3<S>&, S, Vec6<S>&,           \
                                      Mat<S, 6, 13>&, Mat6<S>&);                            \
  template Status solvedCameraCovariance<S>(const CameraModel<S>&, const Pose<S>&,           \
                                            const ReferencePoint<S>*, const S*, int,         \
                                            const EngineParams<S>&, CameraCovariance<S>*);
DIDSLAM_INSTANTIATE(float)
DIDSLAM_INSTANTIATE(double)
#undef DIDSLAM_INSTANTIATE

}  // namespace didslam
