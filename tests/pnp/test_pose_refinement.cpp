// The reprojection Jacobian of the PnP refinement against central
// differences of the perturbation it is the derivative of (STYLE 12): random
// poses and points, zero rotation, points near the image border (where the
// distortion is strongest), float and double.
#include <doctest/doctest.h>

#include <random>
#include <string>

#include "pnp/pnp_test_util.hpp"
#include "support/numeric_diff.hpp"

using namespace didslam;
using namespace didslam::test;

namespace {

// d uv / d delta at delta = 0 by central differences of
// uv(perturbPose(pose, delta)), with the analytic one beside it.
template <typename S>
double jacobianError(const CameraModel<S>& cam, const pnp::PoseCW<S>& pose, const Vec3<S>& X_W) {
  Vec2<S> uv;
  Mat<S, 2, 6> J;
  REQUIRE(pnp::reprojectPoint(cam, rotationMatrix(pose.q_CW), pose.t_C, X_W, &uv, &J) ==
          Status::kOk);
  auto f = [&](const Vec6<S>& delta) {
    const pnp::PoseCW<S> p = pnp::perturbPose(pose, delta);
    Vec2<S> out;
    REQUIRE(pnp::reprojectPoint<S>(cam, rotationMatrix(p.q_CW), p.t_C, X_W, &out, nullptr) ==
            Status::kOk);
    return out;
  };
  const Mat<S, 2, 6> J_num =
      centralDifference<2, 6>(f, Vec6<S>::Zero().eval(), S(DiffTolerance<S>::kStep));
  // Relative to the Jacobian's own scale (entries ~f = 420 px per unit).
  return relativeError(J, J_num);
}

}  // namespace

TEST_CASE_TEMPLATE("reprojection Jacobian against central differences", S, float, double) {
  const CameraModel<S> cam = vamrCamera<S>();
  const CameraModel<double> cam_d = vamrCamera<double>();
  std::mt19937 rng(4242u);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  double worst = 0;
  int checked = 0;
  // Random poses and points from the accuracy tests' scenes.
  for (int t = 0; t < 100; ++t) {
    const Scene s = makeScene(rng, t % 2 ? Layout::kPlanar : Layout::kNonPlanar, 4, 0.0, cam_d);
    pnp::PoseCW<S> pose;
    const pnp::PoseCW<double> pd = toPoseCW(s.T_WC);
    pose.q_CW = pd.q_CW.cast<S>();
    pose.t_C = pd.t_C.cast<S>();
    for (int j = 0; j < s.n; ++j) {
      worst = std::max(worst, jacobianError(cam, pose, s.points[j].X_W.cast<S>().eval()));
      ++checked;
    }
  }
  // Zero rotation (q = identity), points on the image border: the pixel of
  // each corner and edge midpoint, 1 px inside, at several depths.
  pnp::PoseCW<S> identity;
  const double W = 751.0, H = 479.0;
  const double border[][2] = {{1, 1}, {W - 1, 1}, {1, H - 1}, {W - 1, H - 1},
                              {W / 2, 1}, {1, H / 2}, {W - 1, H / 2}, {W / 2, H - 1}};
  for (const auto& b : border) {
    Vec2<double> xn;
    REQUIRE(cam_d.unproject(Vec2<double>(b[0], b[1]), xn, nullptr) == Status::kOk);
    for (double depth : {0.2, 0.5, 2.0}) {
      const Vec3<S> X_W = (depth * Vec3<double>(xn(0), xn(1), 1.0)).cast<S>();
      worst = std::max(worst, jacobianError(cam, identity, X_W));
      ++checked;
    }
  }
  MESSAGE(std::string(sizeof(S) == 4 ? "float" : "double"), ": ", checked,
          " Jacobians, worst relative error ", worst);
  CHECK(worst <= DiffTolerance<S>::kTol);
}

TEST_CASE("perturbPose composes the rotation on the left and keeps q unit") {
  // p_C(delta) = exp([dtheta]x) p_C + dt, exactly, for a finite delta.
  std::mt19937 rng(1u);
  std::normal_distribution<double> nd(0.0, 1.0);
  for (int t = 0; t < 50; ++t) {
    pnp::PoseCW<double> pose;
    pose.q_CW = Quat<double>(nd(rng), nd(rng), nd(rng), nd(rng)).normalized();
    pose.t_C = Vec3<double>(nd(rng), nd(rng), nd(rng));
    Vec6<double> delta;
    for (int k = 0; k < 6; ++k) delta(k) = 0.3 * nd(rng);
    const Vec3<double> X_W(nd(rng), nd(rng), nd(rng));
    const pnp::PoseCW<double> moved = pnp::perturbPose(pose, delta);
    const Vec3<double> p_C = rotationMatrix(pose.q_CW) * X_W + pose.t_C;
    const Vec3<double> expected =
        rotationMatrix<double>(quatFromRotationVector<double>(delta.head<3>(), nullptr)) * p_C +
        delta.tail<3>();
    CHECK((rotationMatrix(moved.q_CW) * X_W + moved.t_C - expected).norm() <= 1e-12);
    CHECK(moved.q_CW.norm() == doctest::Approx(1.0).epsilon(1e-15));
  }
}
