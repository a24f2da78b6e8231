#include <didslam/config.hpp>
#include <didslam/status.hpp>
#include <doctest/doctest.h>

#include <cstring>

using namespace didslam;

TEST_CASE("every status has a distinct name") {
  const Status all[] = {Status::kOk, Status::kInvalidArgument, Status::kNonFinite,
                        Status::kNotPositiveDefinite, Status::kCapacityExceeded,
                        Status::kNotFound, Status::kBehindCamera, Status::kOutsideImage,
                        Status::kNotConverged, Status::kDegenerate, Status::kBudgetExhausted,
                        Status::kEndOfStream, Status::kTimeout, Status::kDeviceLost,
                        Status::kUnsupportedFormat, Status::kBadData, Status::kBadState};
  for (Status a : all) {
    CHECK(std::strcmp(toString(a), "unknown status") != 0);
    for (Status b : all)
      if (a != b) CHECK(std::strcmp(toString(a), toString(b)) != 0);
  }
}

TEST_CASE("derived sizes follow the state layout") {
  CHECK(Config::kMaxStateDim == 13 + 6 * Config::kMaxFeatures);
  CHECK(StateLayout::feature(0) == 13);
  CHECK(StateLayout::feature(2) == 25);
}
