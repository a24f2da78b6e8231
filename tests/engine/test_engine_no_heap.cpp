// The engine allocates nothing, ever: the allocation counter reads 0 over a
// whole synthetic sequence (init and every frame, every stage), with all the
// association breakers switched on, and through a loss and a relocalisation.
#include <doctest/doctest.h>

#include "engine/engine_run.hpp"
#include "engine/relocalisation_run.hpp"
#include "support/alloc_counter.hpp"

using namespace didslam;
using namespace didslam::test;

TEST_CASE("zero allocations over a whole sequence") {
  sim::SyntheticCameraConfig c;
  c.frame_count = 200;
  c.noise_sigma = 2.0;
  c.switches.moving_object = true;
  c.switches.repeated_pattern = true;
  c.switches.specular_flicker = true;
  const unsigned long before = allocationCount();
  const RunSummary s = EngineRun<ConfigF>::run(c, syntheticParams<float>(ValidationMethod::kHohct));
  const unsigned long after = allocationCount();
  REQUIRE(s.init_status == Status::kOk);
  MESSAGE("frames " << s.frames << ", matched " << s.matched << ", initialised " << s.initialised
                    << ", removed " << s.removed << ", allocations " << (after - before));
  CHECK(s.frames == 199);
  CHECK(s.initialised > 0);  // promotion, removal and detection all ran
  CHECK(s.removed > 0);
  CHECK(after - before == 0);
}

TEST_CASE("zero allocations through a loss and a relocalisation") {
  using namespace didslam::test::relocalisation;
  Outcome covered;
  const unsigned long before = allocationCount();
  runPair(rail(160), Scenario{Disturbance::kCover, 80, 15}, nullptr, &covered);
  const unsigned long after = allocationCount();
  REQUIRE(covered.init == Status::kOk);
  MESSAGE("lost at " << covered.first_lost << ", relocalised at " << covered.relocalised_at
                     << ", allocations " << (after - before));
  CHECK(covered.relocalisations == 1);
  CHECK(after - before == 0);
}
