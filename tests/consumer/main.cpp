// Uses the installed didslam: the generated capacities must be the ones the
// library was built with, and a library function must link and run.
#include <cstdio>
#include <cstring>

#include <didslam/config.hpp>
#include <didslam/status.hpp>

int main() {
  using didslam::Config;
  const char* ok = didslam::toString(didslam::Status::kOk);
  const char* nonFinite = didslam::toString(didslam::Status::kNonFinite);
  std::printf("didslam consumer: N_max=%d state dim=%d scalar bytes=%zu kOk=\"%s\"\n",
              Config::kMaxFeatures, Config::kMaxStateDim, sizeof(Config::Scalar), ok);
  if (Config::kMaxFeatures != EXPECTED_MAX_FEATURES) {
    std::printf("FAIL: installed header says N_max=%d, the build used %d\n", Config::kMaxFeatures,
                EXPECTED_MAX_FEATURES);
    return 1;
  }
  if (ok == nullptr || nonFinite == nullptr || std::strcmp(ok, nonFinite) == 0) {
    std::printf("FAIL: toString does not name the statuses apart\n");
    return 1;
  }
  std::printf("didslam consumer: OK\n");
  return 0;
}
