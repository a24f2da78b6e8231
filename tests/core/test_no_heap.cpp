// No heap, at run time: the allocation counter reads 0 over 1000 filter steps
// (predict, measurement prediction, joint innovation, batch update, feature
// removal and addition), float and double.
#include <doctest/doctest.h>

#include "support/alloc_counter.hpp"
#include "support/sim_run.hpp"

using namespace didslam;
using namespace didslam::test;

namespace {

template <typename Cfg>
unsigned long allocationsOver1000Steps(int* steps_with_update) {
  using F = Filter<Cfg>;
  using S = typename F::Scalar;
  // Everything big is static, as firmware would hold it.
  static F filter;
  static Sim sim;
  static Measurement<S> meas[F::kMaxMeasurements];
  sim::MeasurementSimParams p;
  p.points = 24;
  REQUIRE(startRun(filter, sim, p, 99) == Status::kOk);
  const CameraModel<S> camera = sim.camera<S>();
  const unsigned long before = allocationCount();
  int updates = 0;
  for (int k = 0; k < 1000; ++k) {
    const int m = stepRun(filter, sim, camera, meas);
    if (m < 0) break;
    updates += m > 0;
    // Every 50 frames: drop the oldest feature and re-add it (the map churn
    // of aging-out), so add/remove and compaction are inside the count.
    if (k % 50 == 49) {
      const Vec6<S> y = filter.feature(0);
      if (filter.removeFeature(0) != Status::kOk) break;
      if (filter.addFeature(y, Mat<S, 6, 13>::Zero(), Mat6<S>::Identity() * S(1e-4), nullptr) !=
          Status::kOk)
        break;
    }
  }
  const unsigned long after = allocationCount();
  *steps_with_update = updates;
  return after - before;
}

}  // namespace

TEST_CASE_TEMPLATE("1000 filter steps allocate nothing", Cfg, ConfigF, ConfigD) {
  int updates = 0;
  const unsigned long allocations = allocationsOver1000Steps<Cfg>(&updates);
  MESSAGE("allocations over 1000 steps: " << allocations << ", steps with an update: " << updates);
  CHECK(allocations == 0);
  // The run really exercised the update (not 1000 prediction-only frames):
  // the sim's points leave the view eventually, so not every frame updates
  // (390 on x86-64; fewer on ARM, where fused multiply-adds change the
  // rounding and so the random trajectory).
  CHECK(updates >= 100);
}
