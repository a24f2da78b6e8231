// SPEC §9: the initial state's covariance and the reference features.
#include <didslam/inverse_depth.hpp>
#include <didslam/metric_start.hpp>
#include <didslam/pnp.hpp>
#include <didslam/rotation.hpp>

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
    st = map.add(filter, y, J_y_xv, P_extra, patch, first_image, filter.pose().q_WC, refs[j].uv, 0);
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
                                      Mat<S, 6, 13>&, Mat6<S>&);
DIDSLAM_INSTANTIATE(float)
DIDSLAM_INSTANTIATE(double)
#undef DIDSLAM_INSTANTIATE

}  // namespace didslam
