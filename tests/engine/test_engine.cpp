// The engine end to end on the synthetic camera: trajectory error against
// the exact ground truth, HOHCT against no validation with a moving object,
// determinism, the bounded map, and bad input.
#include <doctest/doctest.h>

#include <cstdio>

#include "engine/engine_run.hpp"
#include "support/slow_build.hpp"

using namespace didslam;
using namespace didslam::test;

namespace {

using Run = EngineRun<ConfigF>;

void print(const char* label, const RunSummary& s) {
  std::printf("%s: %d frames, RMS %.1f mm, final %.1f mm, max %.1f mm, path %.2f m; "
              "matched %ld rejected %ld initialised %ld removed %ld; max features %d candidates %d; "
              "r=0/1/2/3+: %ld/%ld/%ld/%ld; lost/reset frames %d; digest %016llx\n",
              label, s.frames, 1e3 * s.rms_error_m, 1e3 * s.final_error_m, 1e3 * s.max_error_m,
              s.path_m, s.matched, s.rejected, s.initialised, s.removed, s.max_features,
              s.max_candidates, s.r_hist[0], s.r_hist[1], s.r_hist[2], s.r_hist[3], s.lost_or_reset,
              static_cast<unsigned long long>(s.digest));
}

sim::SyntheticCameraConfig sequence(sim::TrajectoryKind kind, int frames) {
  sim::SyntheticCameraConfig c;
  c.trajectory = kind;
  c.frame_count = frames;
  c.noise_sigma = 2.0;  // grey levels of sensor noise
  return c;
}

// Two engines, with validators a and b, given one rendering of c; both must
// have started.
void runPair(const sim::SyntheticCameraConfig& c, ValidationMethod a, ValidationMethod b, RunSummary out[2]) {
  const EngineParams<float> params[2] = {syntheticParams<float>(a), syntheticParams<float>(b)};
  Run::runSideBySide(c, params, 2, out);
  REQUIRE(out[0].init_status == Status::kOk);
  REQUIRE(out[1].init_status == Status::kOk);
}

}  // namespace

TEST_CASE("rail sequence: the trajectory error stays small and the map stays bounded") {
  const RunSummary s = Run::run(sequence(sim::TrajectoryKind::kRail, 300),
                                syntheticParams<float>(ValidationMethod::kHohct));
  REQUIRE(s.init_status == Status::kOk);
  print("rail, HOHCT", s);
  CHECK(s.frames == 299);
  // Bound: the marker start fixes the scale to ~1 % (0.2 m marker corners
  // at ~2 m with 1 px noise); over a 300-frame rail run the error may grow
  // with the map to a few centimetres — 5 cm is 2 % of the ~2 m path.
  CHECK(s.rms_error_m < 0.05);
  CHECK(s.max_features <= ConfigF::kMaxFeatures);
  CHECK(s.max_candidates <= ConfigF::kMaxCandidates);
  CHECK(s.initialised > 0);  // DI-D really promoted features
  CHECK(s.lost_or_reset == 0);
  // The output of this run, pinned: a refactoring (moving code between
  // files, renaming) must leave it bit-identical; a change of behaviour
  // updates the number in the same commit and says why. Floating-point
  // results depend on the compiler and libm, so it is checked on the
  // toolchain it was recorded with (x86-64, GCC 12, glibc 2.36: Debian 12,
  // host Release) and only reported elsewhere.
#if defined(__x86_64__) && defined(NDEBUG) && !defined(__FMA__) && defined(__GNUC__) && \
    !defined(__clang__) && __GNUC__ == 12 && defined(__GLIBC__) && __GLIBC__ == 2 &&   \
    __GLIBC_MINOR__ == 36
  if (ConfigF::kMaxFeatures == 32 && ConfigF::kMaxCandidates == 32)
    CHECK(s.digest == 0x81b26926f9f2f7c6ull);  // since pose clones (RMS 20.7 -> 13.4 mm)
#else
  MESSAGE("the pinned rail digest is not checked on this toolchain");
#endif
}

namespace {

// HOHCT against no validation with the moving panel (0.5 m square at 1.5 m,
// ~100 px wide in the 424 px image, sweeping 2.4 m in 5 s, up to ~6 px per
// frame), at two timings:
// 1. From 4 s (frame 60, the map full and converged): an object in front of
//    an established map, the paper's situation. HOHCT must be WELL below no
//    validation: summed RMS over three seeds under half (measured 0.12).
// 2. From frame 0 it crosses the view — and the marker — in frames ~25-60,
//    while DI-D promotes the first features (only the 4 marker features
//    exist before): the young map takes wrong pairs from panel points and
//    occluded wall points, and neither run recovers fully. HOHCT must still
//    be below no validation, summed under 0.75 (measured 0.55).
// With the synthetic camera's parameters (sim/engine_params.hpp: R_uv nearer
// the renderer's real match precision, promotions capped per frame) the
// joint tests see the wrong pairs, and an unvalidated filter that trusts its
// matches as much is pulled off. Per seed (scene and noise) HOHCT must beat
// no validation; seeds 1-3 keep a lucky scene from deciding it. Measured
// also with `didslam run --noise 2 --seed N --moving-object-start S
// --validator V` (docs/engine.md, "The synthetic study").
//
// A study of the validators, not of the target: ctest runs it on the host
// Release build only (tests/engine/CMakeLists.txt); HOHCT and none see one
// rendering side by side.
void movingObjectStudy(double start_s, double max_ratio) {
  double sum_hohct = 0, sum_none = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    sim::SyntheticCameraConfig c = sequence(sim::TrajectoryKind::kRail, 300);
    c.seed = seed;
    c.switches.moving_object = true;
    c.switches.moving_object_start_s = start_s;
    RunSummary s[2];
    runPair(c, ValidationMethod::kHohct, ValidationMethod::kNone, s);
    const RunSummary& hohct = s[0];
    const RunSummary& none = s[1];
    std::printf("panel from %.0f s, seed %d:\n", start_s, int(seed));
    print("moving object, HOHCT", hohct);
    print("moving object, none ", none);
    CHECK(hohct.rejected > 0);
    CHECK(none.rejected == 0);
    CHECK(hohct.lost_or_reset == 0);
    CHECK(hohct.rms_error_m < none.rms_error_m);
    sum_hohct += hohct.rms_error_m;
    sum_none += none.rms_error_m;
  }
  std::printf("panel from %.0f s: summed RMS over seeds 1-3, HOHCT %.1f mm, none %.1f mm (ratio %.2f)\n",
              start_s, 1e3 * sum_hohct, 1e3 * sum_none, sum_hohct / sum_none);
  CHECK(sum_hohct < max_ratio * sum_none);
}

}  // namespace

TEST_CASE("moving object from 0 s: HOHCT's error is below no validation's") {
  movingObjectStudy(0.0, 0.75);
}

TEST_CASE("moving object from 4 s: HOHCT's error is well below no validation's") {
  movingObjectStudy(4.0, 0.5);
}

TEST_CASE("DI-D promotions are capped per frame") {
  // Frames 0-39 hold the first burst of promotions (frames ~21-27: the
  // candidates of frame 1 reach the parallax together).
  const sim::SyntheticCameraConfig c = sequence(sim::TrajectoryKind::kRail, 40);
  EngineParams<float> params[2] = {syntheticParams<float>(ValidationMethod::kHohct),
                                   syntheticParams<float>(ValidationMethod::kHohct)};
  params[0].max_promotions_per_frame = 0;  // control: no cap
  params[1].max_promotions_per_frame = 2;
  RunSummary s[2];
  Run::runSideBySide(c, params, 2, s);
  REQUIRE(s[0].init_status == Status::kOk);
  REQUIRE(s[1].init_status == Status::kOk);
  std::printf("promotions in one frame at most: no cap %d, cap 2: %d (in all %ld, %ld)\n",
              s[0].max_initialised, s[1].max_initialised, s[0].initialised, s[1].initialised);
  CHECK(s[0].max_initialised > 2);  // the burst the cap is for exists
  CHECK(s[1].max_initialised <= 2);
  CHECK(s[1].max_initialised > 0);  // and the capped run still promotes
}

TEST_CASE("promotion_sigma_ratio refuses parallax promotions whose depth is not measured") {
  // The rail's first 40 frames hold a burst of parallax promotions (above).
  // A ratio no depth meets refuses them; one every depth meets changes
  // nothing against the test off.
  const sim::SyntheticCameraConfig c = sequence(sim::TrajectoryKind::kRail, 40);
  EngineParams<float> params[2] = {syntheticParams<float>(ValidationMethod::kHohct),
                                   syntheticParams<float>(ValidationMethod::kHohct)};
  RunSummary s[3];
  params[1].promotion_sigma_ratio = 1e-4f;
  Run::runSideBySide(c, params, 2, s);  // s[0]: off, s[1]: 1e-4
  params[1].promotion_sigma_ratio = 1e4f;
  RunSummary pair[2];
  Run::runSideBySide(c, params, 2, pair);
  s[2] = pair[1];
  for (const RunSummary& r : s) REQUIRE(r.init_status == Status::kOk);
  CHECK(pair[0].digest == s[0].digest);  // the rendering repeats exactly
  std::printf("promotions over 40 rail frames: test off %ld, ratio 1e-4 %ld, ratio 1e4 %ld\n",
              s[0].initialised, s[1].initialised, s[2].initialised);
  CHECK(s[0].initialised > 0);
  CHECK(s[1].initialised < s[0].initialised);
  CHECK(s[1].lost_or_reset == 0);
  CHECK(s[2].digest == s[0].digest);
}

TEST_CASE("promotion_track_px drops the parallax promotions whose track no third view confirms") {
  // The rail's burst of parallax promotions (above), with the track test
  // off, at a limit no track meets (it drops every candidate that reaches
  // the parallax with a third view) and at one every track meets (it drops
  // none, so the run is the test off's bit for bit).
  const sim::SyntheticCameraConfig c = sequence(sim::TrajectoryKind::kRail, 40);
  EngineParams<float> params[2] = {syntheticParams<float>(ValidationMethod::kHohct),
                                   syntheticParams<float>(ValidationMethod::kHohct)};
  params[0].promotion_track_px = 0;  // off
  params[1].promotion_track_px = 1e-6f;
  RunSummary tight[2], loose[2];
  Run::runSideBySide(c, params, 2, tight);
  params[1].promotion_track_px = 1e4f;
  Run::runSideBySide(c, params, 2, loose);
  for (const RunSummary& r : tight) REQUIRE(r.init_status == Status::kOk);
  for (const RunSummary& r : loose) REQUIRE(r.init_status == Status::kOk);
  std::printf("promotions over 40 rail frames: track test off %ld, 1e-6 px %ld, 1e4 px %ld\n",
              tight[0].initialised, tight[1].initialised, loose[1].initialised);
  CHECK(tight[0].initialised > 0);
  CHECK(tight[1].initialised < tight[0].initialised);
  CHECK(tight[1].lost_or_reset == 0);
  CHECK(loose[1].digest == loose[0].digest);  // no track fails 1e4 px: as off
}

TEST_CASE("pose clones keep the position's covariance consistent on a drone's sweep") {
  // The sweep replaces its map about five times (docs/results.md, "A drone's
  // sweep"). Without clones, DI-D enters pose 1's covariance as noise
  // independent of the camera, each new feature counts as an absolute
  // reference, and the filter grows sure of a drifting position; with them
  // (EngineParams::pose_clones) its covariance keeps up with its error.
  // The library defaults, as a user's engine has them.
  sim::SyntheticCameraConfig c = sequence(sim::TrajectoryKind::kSweep, 450);
  EngineParams<float> params[2] = {EngineParams<float>{}, EngineParams<float>{}};
  params[0].pose_clones = 0;
  params[1].pose_clones = 4;
  for (std::uint64_t seed : {1ull, 4ull}) {
    c.seed = seed;
    RunSummary s[2];
    Run::runSideBySide(c, params, 2, s);
    REQUIRE(s[0].init_status == Status::kOk);
    REQUIRE(s[1].init_status == Status::kOk);
    const double nees[2] = {s[0].nees_sum / s[0].frames, s[1].nees_sum / s[1].frames};
    std::printf("sweep seed %llu: mean position NEES %.2f without clones, %.2f with; RMS error "
                "%.3f / %.3f m\n",
                static_cast<unsigned long long>(seed), nees[0], nees[1], s[0].rms_error_m,
                s[1].rms_error_m);
    CHECK(s[1].lost_or_reset == 0);
    CHECK(nees[1] < 6.0);  // twice the 3 of a consistent filter
    CHECK(nees[0] > nees[1]);
  }
}

TEST_CASE("the same input gives bit-identical output") {
  // 120 frames (60 in a slow build, support/slow_build.hpp): DI-D promotes
  // its first features within both.
  sim::SyntheticCameraConfig c = sequence(sim::TrajectoryKind::kRail, kSlowBuild ? 60 : 120);
  c.switches.specular_flicker = true;
  // Two engines given the same frames (one rendering; the camera's own
  // determinism is test_port_sim's) must agree bit for bit.
  RunSummary s[2];
  runPair(c, ValidationMethod::kHohct, ValidationMethod::kHohct, s);
  const RunSummary& a = s[0];
  const RunSummary& b = s[1];
  CHECK(a.initialised > 0);  // the run reached DI-D promotion
  CHECK(a.frames == b.frames);
  CHECK(a.digest == b.digest);
  CHECK(a.matched == b.matched);
  // Other sensor noise changes the output (the digest is sensitive).
  c.seed = 2;
  const RunSummary other = Run::run(c, syntheticParams<float>(ValidationMethod::kHohct));
  CHECK(other.digest != a.digest);
}

TEST_CASE("a full map is handled, not an error") {
  // Many candidates, easy promotion: the state fills to N_max and stays
  // there. Without pose clones every slot is a point; with them (the
  // default) the clones held take their slots, at most pose_clones.
  EngineParams<float> p[2] = {syntheticParams<float>(ValidationMethod::kHohct),
                              syntheticParams<float>(ValidationMethod::kHohct)};
  for (EngineParams<float>& q : p) {
    q.min_features_on_screen = 1000;
    q.b_min = 0.02f;
    q.alpha_min = 0.03f;
  }
  p[0].pose_clones = 0;
  RunSummary s[2];
  Run::runSideBySide(sequence(sim::TrajectoryKind::kRail, 150), p, 2, s);
  for (const RunSummary& r : s) {
    REQUIRE(r.init_status == Status::kOk);
    print("full map", r);
    CHECK(r.max_candidates <= ConfigF::kMaxCandidates);
    CHECK(r.lost_or_reset == 0);
  }
  CHECK(s[0].max_features == ConfigF::kMaxFeatures);
  CHECK(s[1].max_features >= ConfigF::kMaxFeatures - p[1].pose_clones);
  CHECK(s[1].max_features < ConfigF::kMaxFeatures);
}

TEST_CASE("detection's per-call arrays lie in the filter's scratch, clear of the detector's") {
  // CandidateStore::detect puts the corners found, the pixels to avoid and
  // the occupied cells past the detector's workspace in the borrowed P H^T
  // scratch: disjoint from it and from each other, and inside the scratch.
  // (That the engine's output is unchanged by it is the digest tests'.)
  using Store = CandidateStore<ConfigF>;
  CHECK(Store::kCornersOffset >= CornerDetector::kWorkspaceBytes);
  CHECK(Store::kAvoidOffset >= Store::kCornersOffset + sizeof(Corner) * Store::kCapacity);
  CHECK(Store::kOccupiedOffset >=
        Store::kAvoidOffset + sizeof(PixelCoord) * (ConfigF::kMaxFeatures + Store::kCapacity));
  CHECK(Store::kDetectArraysEnd == Store::kOccupiedOffset + CornerDetector::kMaxCells);
  CHECK(Store::kDetectArraysInFilterScratch ==
        (Store::kDetectsInFilterScratch &&
         Store::kDetectArraysEnd <= Filter<ConfigF>::kScratchBytes));
  if (Store::kDetectArraysInFilterScratch)
    CHECK(sizeof(Store) < sizeof(Store::Candidate) * Store::kCapacity + 256);
}
