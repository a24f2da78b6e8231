// solvePnP allocates nothing (SPEC §11): the run-time allocation counter
// (tests/support/alloc_counter.hpp) reads 0 over successful solves, planar
// and non-planar, every n, float and double, and over each failure path.
#include <didslam/pnp.hpp>
#include <doctest/doctest.h>

#include <random>
#include <vector>

#include "pnp/pnp_test_util.hpp"
#include "support/alloc_counter.hpp"

using namespace didslam;
using namespace didslam::test;

namespace {
inline void escape(void* p) { asm volatile("" : : "g"(p) : "memory"); }
}  // namespace

TEST_CASE("the counter sees allocations in this binary (control)") {
  const unsigned long before = allocationCount();
  std::vector<int>* v = new std::vector<int>(100);
  escape(v);
  delete v;
  CHECK(allocationCount() - before >= 2);
}

TEST_CASE("solvePnP allocates nothing") {
  // Scenes first, outside the measured region.
  const CameraModel<double> cam_d = vamrCamera<double>();
  const CameraModel<float> cam_f = vamrCamera<float>();
  std::mt19937 rng(3u);
  static Scene scenes[20];
  static ReferencePoint<float> pts_f[20][kPnPMaxPoints];
  const int sizes[] = {4, 5, 6, 10, 20, 64};
  int count = 0;
  for (Layout layout : {Layout::kPlanar, Layout::kNonPlanar})
    for (int n : sizes) {
      scenes[count] = makeScene(rng, layout, n, 0.7, cam_d);
      castPoints(scenes[count], pts_f[count]);
      ++count;
    }
  // Failure paths: an outlier (kNotConverged), coincident points
  // (kDegenerate), mirrored points (kDegenerate behind the camera).
  Scene bad[3] = {scenes[3], scenes[8], scenes[8]};
  bad[0].points[2].uv += Vec2<double>(40, 30);
  bad[1].points[1].X_W = bad[1].points[0].X_W;
  for (int j = 0; j < bad[2].n; ++j) bad[2].points[j].X_W = 2.0 * bad[2].T_WC.r_WC - bad[2].points[j].X_W;

  int ok_count = 0, fail_count = 0;
  const unsigned long before = allocationCount();
  for (int i = 0; i < count; ++i) {
    PnPResult<double> rd;
    PnPResult<float> rf;
    ok_count += solvePnP(cam_d, scenes[i].points, scenes[i].n, PnPParams<double>{}, &rd) == Status::kOk;
    ok_count += solvePnP(cam_f, pts_f[i], scenes[i].n, PnPParams<float>{}, &rf) == Status::kOk;
  }
  for (const Scene& s : bad) {
    PnPResult<double> rd;
    fail_count += solvePnP(cam_d, s.points, s.n, PnPParams<double>{}, &rd) != Status::kOk;
  }
  const unsigned long allocations = allocationCount() - before;
  CHECK(ok_count == 2 * count);
  CHECK(fail_count == 3);
  CHECK(allocations == 0);
}
