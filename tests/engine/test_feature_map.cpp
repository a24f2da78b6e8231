// The bounded map (SPEC §8): entries follow the filter's slots through adds
// and removals, aging-out and rejection counts remove the right features,
// and the inverse-depth prior is the median over the visible ones.
#include <didslam/feature_map.hpp>
#include <didslam/state_layout.hpp>
#include <doctest/doctest.h>

using namespace didslam;

namespace {

using L = StateLayout;
using Map = FeatureMap<ConfigD>;

void startFilter(Filter<ConfigD>& filter) {
  CameraState<double> xv = CameraState<double>::Zero();
  xv(L::kQ) = 1.0;
  REQUIRE(filter.reset(xv, CameraCovariance<double>::Identity() * 1e-4) == Status::kOk);
}

// Feature k: a ray along +Z from the origin with inverse depth rho.
Status addFeature(Filter<ConfigD>& filter, Map& map, double rho, std::uint32_t frame, bool reference = false) {
  Vec6<double> y = Vec6<double>::Zero();
  y(L::kRho) = rho;
  const Mat<double, 6, 13> J = Mat<double, 6, 13>::Zero();
  const Mat6<double> P_extra = Mat6<double>::Identity() * 1e-3;
  return map.add(filter, y, J, P_extra, Patch{}, GreyImageView{}, Quat<double>(1, 0, 0, 0),
                 Vec2<double>(rho, 0.0), frame, reference);
}

}  // namespace

TEST_CASE("entries follow the filter's slots through adds and removals") {
  Filter<ConfigD> filter;
  startFilter(filter);
  Map map;
  map.clear();
  for (int k = 0; k < 4; ++k) REQUIRE(addFeature(filter, map, 0.1 * (k + 1), 0) == Status::kOk);
  CHECK(filter.featureCount() == 4);
  for (int k = 0; k < 4; ++k) CHECK(map[k].id == std::uint32_t(k));
  REQUIRE(map.removeAt(filter, 1) == Status::kOk);
  CHECK(filter.featureCount() == 3);
  // Slots 1 and 2 now hold what were 2 and 3, in the filter and the map alike.
  const std::uint32_t ids[] = {0, 2, 3};
  for (int k = 0; k < 3; ++k) {
    CHECK(map[k].id == ids[k]);
    CHECK(filter.feature(k)(L::kRho) == doctest::Approx(0.1 * (ids[k] + 1)));
    CHECK(map[k].uv(0) == doctest::Approx(filter.feature(k)(L::kRho)));
  }
  CHECK(map.removeAt(filter, 7) == Status::kNotFound);
  CHECK(filter.featureCount() == 3);
  // Ids keep counting up; clear() restarts them.
  REQUIRE(addFeature(filter, map, 0.5, 0) == Status::kOk);
  CHECK(map[3].id == 4u);
  map.clear();
  startFilter(filter);
  REQUIRE(addFeature(filter, map, 0.5, 0) == Status::kOk);
  CHECK(map[0].id == 0u);
}

TEST_CASE("a full filter refuses a feature and leaves the map as it was") {
  Filter<ConfigD> filter;
  startFilter(filter);
  Map map;
  for (int k = 0; k < ConfigD::kMaxFeatures; ++k)
    REQUIRE(addFeature(filter, map, 0.5, 0) == Status::kOk);
  const std::uint32_t last_id = map[ConfigD::kMaxFeatures - 1].id;
  CHECK(addFeature(filter, map, 0.5, 0) == Status::kCapacityExceeded);
  CHECK(filter.featureCount() == ConfigD::kMaxFeatures);
  REQUIRE(map.removeAt(filter, 0) == Status::kOk);
  REQUIRE(addFeature(filter, map, 0.5, 0) == Status::kOk);
  CHECK(map[ConfigD::kMaxFeatures - 1].id == last_id + 1);  // no id spent on a refusal
}

TEST_CASE("validation results age the map: old and repeatedly rejected features leave") {
  Filter<ConfigD> filter;
  startFilter(filter);
  Map map;
  for (int k = 0; k < 4; ++k) REQUIRE(addFeature(filter, map, 0.2, 0) == Status::kOk);
  // Frame 5: features 0 and 1 measured; 0 accepted, 1 rejected.
  Measurement<double> meas[2];
  meas[0].feature = 0;
  meas[1].feature = 1;
  const std::uint8_t accepted[2] = {1, 0};
  map.recordValidation(meas, accepted, 2, true, 5);
  CHECK(map[0].last_matched == 5u);
  CHECK(map[0].rejections == 0);
  CHECK(map[1].last_matched == 0u);
  CHECK(map[1].rejections == 1);
  // An accepted pair whose update was skipped is neither matched nor rejected.
  map.recordValidation(meas, accepted, 1, false, 6);
  CHECK(map[0].last_matched == 5u);
  // Two more rejections of feature 1: with reject_max 3 it leaves at once.
  map.recordValidation(meas, accepted, 2, true, 7);
  map.recordValidation(meas, accepted, 2, true, 8);
  CHECK(map[1].rejections == 3);
  CHECK(map.ageOut(filter, 8, 10, 3) == 1);
  CHECK(filter.featureCount() == 3);
  CHECK(map[1].id == 2u);
  // Features 2 and 3 (now slots 1, 2) were last matched at frame 0: at
  // frame 10 with age_max 10 they stay, at frame 11 they leave; feature 0,
  // matched at frame 8, stays.
  CHECK(map.ageOut(filter, 10, 10, 3) == 0);
  CHECK(map.ageOut(filter, 11, 10, 3) == 2);
  REQUIRE(filter.featureCount() == 1);
  CHECK(map[0].id == 0u);
}

TEST_CASE("a reference point stays through rejections and leaves only when long unmatched") {
  Filter<ConfigD> filter;
  startFilter(filter);
  Map map;
  REQUIRE(addFeature(filter, map, 0.2, 0, /*reference=*/true) == Status::kOk);
  REQUIRE(addFeature(filter, map, 0.2, 0) == Status::kOk);
  CHECK(map[0].reference);
  CHECK_FALSE(map[1].reference);
  // Both rejected on frames 1..5: the DI-D feature leaves, the reference
  // point stays (a rejection refuses a match, not a known point).
  Measurement<double> meas[2];
  meas[0].feature = 0;
  meas[1].feature = 1;
  const std::uint8_t rejected[2] = {0, 0};
  for (std::uint32_t f = 1; f <= 5; ++f) map.recordValidation(meas, rejected, 2, true, f);
  CHECK(map[0].rejections == 5);
  CHECK(map.ageOut(filter, 5, 10, 3) == 1);
  REQUIRE(filter.featureCount() == 1);
  CHECK(map[0].reference);
  // Unmatched since frame 0: it stays up to kReferenceAgeFactor x age_max.
  const std::uint32_t limit = std::uint32_t(Map::kReferenceAgeFactor * 10);
  CHECK(map.ageOut(filter, 11, 10, 3) == 0);
  CHECK(map.ageOut(filter, limit, 10, 3) == 0);
  CHECK(map.ageOut(filter, limit + 1, 10, 3) == 1);
  CHECK(filter.featureCount() == 0);
}

TEST_CASE("the inverse-depth prior is the median over visible features with positive rho") {
  Filter<ConfigD> filter;
  startFilter(filter);
  Map map;
  const double rhos[] = {0.9, 0.1, 0.5, -0.2, 0.3, 2.0};
  for (double r : rhos) REQUIRE(addFeature(filter, map, r, 0) == Status::kOk);
  for (int k = 0; k < 6; ++k) map[k].visible = true;
  map[5].visible = false;  // the 2.0 is out of view
  CHECK(map.visibleCount(filter.featureCount()) == 5);
  // Visible with rho > 0: 0.9, 0.1, 0.5, 0.3 -> the upper median, 0.5.
  CHECK(map.medianVisibleInverseDepth(filter, 7.0) == doctest::Approx(0.5));
  for (int k = 0; k < 6; ++k) map[k].visible = false;
  CHECK(map.visibleCount(filter.featureCount()) == 0);
  CHECK(map.medianVisibleInverseDepth(filter, 7.0) == 7.0);
}

TEST_CASE("the feature out of view validated longest ago is the one to make room with") {
  Filter<ConfigD> filter;
  startFilter(filter);
  Map map;
  // Last matched at frames 5, 2, 9, 2, 7: slots 1 and 3 tie at frame 2.
  const std::uint32_t matched[] = {5, 2, 9, 2, 7};
  for (std::uint32_t f : matched) REQUIRE(addFeature(filter, map, 0.5, f) == Status::kOk);
  for (int k = 0; k < 5; ++k) map[k].visible = false;
  CHECK(map.longestUnseen(filter.featureCount()) == 1);  // the lower slot of the tie
  map[1].visible = true;
  CHECK(map.longestUnseen(filter.featureCount()) == 3);
  map[3].visible = true;
  CHECK(map.longestUnseen(filter.featureCount()) == 0);
  for (int k = 0; k < 5; ++k) map[k].visible = true;
  CHECK(map.longestUnseen(filter.featureCount()) == -1);  // all in view: none
  CHECK(map.longestUnseen(0) == -1);
}

TEST_CASE("a pose clone is found by its frame and is never aged out nor given up for room") {
  // SPEC §7's pose clone (FeatureMap::addClone): a slot of the filter that is
  // not a point. The candidate store removes it; the map's own rules skip it.
  Filter<ConfigD> filter;
  startFilter(filter);
  Map map;
  map.clear();
  REQUIRE(addFeature(filter, map, 0.2, 0) == Status::kOk);
  Mat<double, 6, 13> J = Mat<double, 6, 13>::Zero();
  J.block<3, 3>(0, L::kR).setIdentity();
  REQUIRE(map.addClone(filter, J, Mat6<double>::Identity() * 1e-6, 3) == Status::kOk);
  REQUIRE(addFeature(filter, map, 0.4, 3) == Status::kOk);
  CHECK(filter.featureCount() == 3);
  CHECK(map.cloneCount(3) == 1);
  CHECK(map.cloneOf(3, 3) == 1);
  CHECK(map.cloneOf(2, 3) == -1);
  CHECK(map[1].clone);
  CHECK_FALSE(map[1].visible);
  CHECK(map[1].id == 1u);
  for (int r = 0; r < 6; ++r) CHECK(filter.feature(1)(r) == 0.0);  // the errors start at zero
  // Its covariance is the camera position's copy (the J above) and the floor.
  CHECK(filter.P()(L::feature(1), L::feature(1)) == doctest::Approx(1e-4 + 1e-6));
  CHECK(filter.P()(L::feature(1), L::kR) == doctest::Approx(1e-4));
  // Out of view and long unmatched, the points leave and the clone stays;
  // it is never the one to make room with.
  for (int i = 0; i < 3; ++i) map[i].visible = false;
  CHECK(map.longestUnseen(3) == 0);
  CHECK(map.ageOut(filter, 1000, 10, 3) == 2);
  REQUIRE(filter.featureCount() == 1);
  CHECK(map[0].clone);
  CHECK(map.longestUnseen(1) == -1);
  CHECK(map.cloneOf(3, 1) == 0);
  REQUIRE(map.removeAt(filter, 0) == Status::kOk);
  CHECK(map.cloneCount(filter.featureCount()) == 0);
}
