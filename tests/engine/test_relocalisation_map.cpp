// The relocalisation map (SPEC §8a): points kept under their feature's id,
// the same feature kept again replaces its point, a full map replaces the
// point kept longest ago, and bad input is refused without a change.
#include <didslam/relocalisation_map.hpp>
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <limits>

using namespace didslam;

namespace {

using Map = RelocalisationMap<ConfigD>;

// A patch whose pixels all read `grey`, so a kept point's patch says which
// call kept it.
Patch patchOf(std::uint8_t grey) {
  std::uint8_t pixels[Patch::kPixels];
  std::memset(pixels, grey, sizeof pixels);
  Patch p;
  REQUIRE(p.assign(pixels) == Status::kOk);
  return p;
}

}  // namespace

TEST_CASE("points are kept in order until the map is full") {
  static Map map;
  map.clear();
  for (int k = 0; k < Map::kCapacity; ++k)
    REQUIRE(map.keep(Vec3<double>(k, 0, 1), 0.01, patchOf(std::uint8_t(k)), std::uint32_t(k),
                     std::uint32_t(10 + k)) == Status::kOk);
  CHECK(map.count() == Map::kCapacity);
  for (int k = 0; k < Map::kCapacity; ++k) {
    CHECK(map[k].X_W(0) == doctest::Approx(k));
    CHECK(map[k].feature_id == std::uint32_t(k));
    CHECK(map[k].frame == std::uint32_t(10 + k));
    CHECK(map[k].pixels[0] == std::uint8_t(k));
  }
}

TEST_CASE("keeping a feature again replaces its point with the newer estimate") {
  static Map map;
  map.clear();
  REQUIRE(map.keep(Vec3<double>(1, 2, 3), 0.05, patchOf(1), 7, 20) == Status::kOk);
  REQUIRE(map.keep(Vec3<double>(4, 5, 6), 0.05, patchOf(2), 8, 21) == Status::kOk);
  REQUIRE(map.keep(Vec3<double>(1.1, 2, 3), 0.02, patchOf(3), 7, 30) == Status::kOk);
  CHECK(map.count() == 2);
  CHECK(map[0].X_W(0) == doctest::Approx(1.1));
  CHECK(map[0].sigma_m == doctest::Approx(0.02));
  CHECK(map[0].frame == 30u);
  CHECK(map[0].pixels[0] == 3);
  // rebind: the point is feature 40 now (after a relocalisation); keeping 40 replaces it.
  map.rebind(1, 40);
  REQUIRE(map.keep(Vec3<double>(4.2, 5, 6), 0.01, patchOf(4), 40, 31) == Status::kOk);
  CHECK(map.count() == 2);
  CHECK(map[1].X_W(0) == doctest::Approx(4.2));
  CHECK(map[1].feature_id == 40u);
}

TEST_CASE("a full map replaces the point kept longest ago") {
  static Map map;
  map.clear();
  // Frames kept out of order: slot 2 holds the oldest.
  for (int k = 0; k < Map::kCapacity; ++k)
    REQUIRE(map.keep(Vec3<double>(k, 0, 1), 0.01, patchOf(1), std::uint32_t(k),
                     std::uint32_t(k == 2 ? 5 : 100 + k)) == Status::kOk);
  REQUIRE(map.keep(Vec3<double>(-1, 0, 1), 0.01, patchOf(9), 1000, 500) == Status::kOk);
  CHECK(map.count() == Map::kCapacity);
  CHECK(map[2].feature_id == 1000u);
  CHECK(map[2].pixels[0] == 9);
  // Next the oldest is slot 0 (frame 100).
  REQUIRE(map.keep(Vec3<double>(-2, 0, 1), 0.01, patchOf(8), 1001, 501) == Status::kOk);
  CHECK(map[0].feature_id == 1001u);
}

TEST_CASE("bad input is refused and changes nothing") {
  static Map map;
  map.clear();
  REQUIRE(map.keep(Vec3<double>(1, 2, 3), 0.01, patchOf(1), 1, 1) == Status::kOk);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(map.keep(Vec3<double>(nan, 0, 0), 0.01, patchOf(1), 2, 2) == Status::kNonFinite);
  CHECK(map.keep(Vec3<double>(0, 0, 1), nan, patchOf(1), 2, 2) == Status::kNonFinite);
  CHECK(map.keep(Vec3<double>(0, 0, 1), 0.01, Patch{}, 2, 2) == Status::kInvalidArgument);
  CHECK(map.count() == 1);
  CHECK(map[0].X_W(0) == doctest::Approx(1));
}
