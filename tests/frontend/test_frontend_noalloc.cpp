// The front end allocates nothing (SPEC §11): every entry point, good and
// bad input, counted by the run-time allocation counter.
#include <didslam/active_search.hpp>
#include <didslam/candidate_tracker.hpp>
#include <didslam/corner_detector.hpp>
#include <didslam/patch.hpp>
#include <didslam/zncc.hpp>
#include <doctest/doctest.h>

#include <cstring>

#include "frontend/frontend_images.hpp"
#include "support/alloc_counter.hpp"

using namespace didslam;
using namespace didslam::test;

namespace {
TestImage gA;
TestImage gB;
CornerDetector gDetector;
std::uint8_t gOccupied[CornerDetector::kMaxCells];
CornerDetector::CellCorner gWorkspace[CornerDetector::kMaxCells];
}  // namespace

TEST_CASE("front end: zero heap allocations over patches, ZNCC, search, tracking, detection") {
  renderTexture(gA, 200, 150, 1u);
  renderTexture(gB, 200, 150, 1u, 0.7, -1.2);
  CornerDetectorParams dp;
  dp.cell_size_px = 25;
  dp.max_cells_per_call = 48;
  std::memset(gOccupied, 0, sizeof gOccupied);
  Corner corners[32];

  const unsigned long before = allocationCount();
  int work = 0;
  for (int frame = 0; frame < 20; ++frame) {
    Patch p;
    if (p.extract(gA.view(), 60 + frame, 50) == Status::kOk) ++work;
    float s = 0;
    if (zncc(p, gB.view(), 61 + frame, 49, s) == Status::kOk && s > 0.5f) ++work;
    PatchMatch<float> mf;
    Mat2<float> Sf;
    Sf << 6.0f, 1.0f, 1.0f, 5.0f;
    if (activeSearch(p, gB.view(), Vec2<float>(61.0f + float(frame), 49.0f), Sf,
                     ActiveSearchParams<float>{}, mf) == Status::kOk &&
        mf.outcome == MatchOutcome::kMatched)
      ++work;
    PatchMatch<double> md;
    Mat2<double> Sd;
    Sd << 6.0, 1.0, 1.0, 5.0;
    if (activeSearch(p, gB.view(), Vec2<double>(61.0 + frame, 49.0), Sd,
                     ActiveSearchParams<double>{}, md) == Status::kOk &&
        md.outcome == MatchOutcome::kMatched)
      ++work;
    Sd << 1.0, 2.0, 2.0, 1.0;  // bad input too
    if (activeSearch(p, gB.view(), Vec2<double>(61.0, 49.0), Sd, ActiveSearchParams<double>{},
                     md) == Status::kNotPositiveDefinite)
      ++work;
    if (trackPatch(p, gB.view(), Vec2<float>(60.0f + float(frame), 50.0f), TrackParams{}, mf) ==
            Status::kOk &&
        mf.outcome == MatchOutcome::kMatched)
      ++work;
    if (gDetector.init(dp) == Status::kOk) ++work;
    int count = 0;
    if (gDetector.detect(gA.view(), gOccupied, gDetector.gridCols(200) * gDetector.gridRows(150),
                         nullptr, 0, frame, corners, 32, count, gWorkspace) == Status::kOk &&
        count > 0)
      ++work;
  }
  const unsigned long after = allocationCount();
  CHECK(work == 20 * 8);
  CHECK(after - before == 0);
}
