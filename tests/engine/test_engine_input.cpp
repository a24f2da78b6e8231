// Bad input to the engine: every kind gets a status, no crash, and the
// engine keeps going.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "engine/engine_run.hpp"

using namespace didslam;
using namespace didslam::test;

namespace {

using Run = EngineRun<ConfigF>;
using E = Engine<ConfigF>;

struct Setup {
  sim::SyntheticCameraConfig config;
  CameraIntrinsics<float> calibration;
  ReferencePoint<float> refs[8];
  int n = 0;
  static std::uint8_t frames[40][424 * 240];
  std::int64_t times[40] = {};
  Setup() {
    config.frame_count = 40;
    config.noise_sigma = 2.0;
    alignas(sim::SyntheticCamera) static unsigned char storage[sizeof(sim::SyntheticCamera)];
    sim::SyntheticCamera& cam = *new (storage) sim::SyntheticCamera(config, Run::buffer, sizeof Run::buffer);
    REQUIRE(cam.open() == Status::kOk);
    CameraFormat fmt;
    REQUIRE(cam.configure(CameraRequest{}, &fmt) == Status::kOk);
    REQUIRE(cam.start() == Status::kOk);
    calibration = Run::intrinsicsOf(cam);
    n = Run::referencesOf(cam, refs);
    REQUIRE(n == 4);
    for (int k = 0; k < 40; ++k) {
      Frame f;
      REQUIRE(cam.acquire(0, &f) == Status::kOk);
      std::memcpy(frames[k], f.image.data, sizeof frames[k]);
      times[k] = f.timestamp_ns;
      REQUIRE(cam.release() == Status::kOk);
    }
    cam.~SyntheticCamera();
  }
  Frame frame(int k) const {
    Frame f;
    f.image = GreyImageView{frames[k], 424, 240, 424};
    f.timestamp_ns = times[k];
    f.sequence = std::uint32_t(k);
    return f;
  }
};
std::uint8_t Setup::frames[40][424 * 240];

}  // namespace

TEST_CASE("engine: bad frames are refused or survived, and tracking continues") {
  static Setup s;
  E& e = Run::engine;
  const EngineParams<float> p = syntheticParams<float>(ValidationMethod::kHohct);
  REQUIRE(e.init(s.calibration, p, s.frame(0), s.refs, s.n) == Status::kOk);
  for (int k = 1; k < 10; ++k) REQUIRE(e.processFrame(s.frame(k)).status == Status::kOk);
  const Pose<float> before = e.processFrame(s.frame(10)).pose;

  SUBCASE("null pointer, wrong size, repeated and backwards time stamps") {
    Frame bad = s.frame(11);
    bad.image.data = nullptr;
    CHECK(e.processFrame(bad).status == Status::kInvalidArgument);
    bad = s.frame(11);
    bad.image.width = 320;
    CHECK(e.processFrame(bad).status == Status::kBadData);
    bad = s.frame(11);
    bad.image.stride = 100;  // < width
    CHECK(e.processFrame(bad).status == Status::kInvalidArgument);
    bad = s.frame(10);  // repeated time stamp
    CHECK(e.processFrame(bad).status == Status::kBadData);
    bad = s.frame(5);  // backwards
    CHECK(e.processFrame(bad).status == Status::kBadData);
    // Refused frames changed nothing: the next good frame continues.
    const FrameResult<float> r = e.processFrame(s.frame(11));
    CHECK(r.status == Status::kOk);
    CHECK(r.matched > 0);
    CHECK((r.pose.r_WC - before.r_WC).norm() < 0.05f);
  }
  SUBCASE("all-black and saturated frames: processed, degraded, then recovered") {
    static std::uint8_t black[424 * 240], white[424 * 240];
    std::memset(black, 0, sizeof black);
    std::memset(white, 255, sizeof white);
    Frame f = s.frame(11);
    f.image.data = black;
    FrameResult<float> r = e.processFrame(f);
    CHECK(r.status == Status::kOk);
    CHECK(r.matched == 0);
    CHECK(r.state == TrackingState::kDegraded);
    f = s.frame(12);
    f.image.data = white;
    r = e.processFrame(f);
    CHECK(r.status == Status::kOk);
    CHECK(r.matched == 0);
    // Back to real frames: matches again.
    int matched = 0;
    for (int k = 13; k < 20; ++k) matched += e.processFrame(s.frame(k)).matched;
    CHECK(matched > 0);
  }
  SUBCASE("a huge time gap resets the velocities and is reported") {
    Frame f = s.frame(11);
    f.timestamp_ns += 3600ll * 1000000000ll;  // an hour later
    const FrameResult<float> r = e.processFrame(f);
    CHECK(r.status == Status::kOk);
    CHECK(r.time_gap);
    CHECK(r.state != TrackingState::kOk);
    CHECK(r.pose.r_WC.allFinite());
  }
}

TEST_CASE("engine: bad init input gives a status and no engine") {
  static Setup s;
  E& e = Run::engine;
  const EngineParams<float> p = syntheticParams<float>(ValidationMethod::kHohct);
  CHECK(e.init(s.calibration, p, s.frame(0), s.refs, 3) == Status::kInvalidArgument);
  CHECK(!e.initialised());
  CHECK(e.processFrame(s.frame(1)).status == Status::kBadState);
  ReferencePoint<float> refs[4];
  for (int j = 0; j < 4; ++j) refs[j] = s.refs[j];
  refs[2].X_W(1) = NAN;
  CHECK(e.init(s.calibration, p, s.frame(0), refs, 4) == Status::kNonFinite);
  for (int j = 0; j < 4; ++j) refs[j] = s.refs[j];
  refs[1].uv = Vec2<float>(-50, 10);  // off-image
  CHECK(e.init(s.calibration, p, s.frame(0), refs, 4) == Status::kOutsideImage);
  for (int j = 0; j < 4; ++j) refs[j] = s.refs[j];
  refs[3].X_W = refs[0].X_W;  // degenerate: coincident points
  CHECK(e.init(s.calibration, p, s.frame(0), refs, 4) == Status::kDegenerate);
  for (int j = 0; j < 4; ++j) refs[j] = s.refs[j];
  refs[2].uv += Vec2<float>(25, -18);  // reprojects badly
  CHECK(e.init(s.calibration, p, s.frame(0), refs, 4) == Status::kNotConverged);
  CameraIntrinsics<float> k = s.calibration;
  k.fx = NAN;
  CHECK(e.init(k, p, s.frame(0), s.refs, s.n) == Status::kNonFinite);
  Frame f = s.frame(0);
  f.image.height = 200;
  CHECK(e.init(s.calibration, p, f, s.refs, s.n) == Status::kBadData);
  EngineParams<float> bad = p;
  bad.sigma_px = -1;
  CHECK(e.init(s.calibration, bad, s.frame(0), s.refs, s.n) == Status::kInvalidArgument);
  bad = p;
  bad.max_promotions_per_frame = -1;
  CHECK(e.init(s.calibration, bad, s.frame(0), s.refs, s.n) == Status::kInvalidArgument);
  for (float ratio : {-0.05f, NAN, INFINITY}) {
    bad = p;
    bad.promotion_sigma_ratio = ratio;
    CHECK(e.init(s.calibration, bad, s.frame(0), s.refs, s.n) == Status::kInvalidArgument);
  }
  for (float px : {-1.0f, NAN, INFINITY}) {
    bad = p;
    bad.promotion_track_px = px;
    CHECK(e.init(s.calibration, bad, s.frame(0), s.refs, s.n) == Status::kInvalidArgument);
  }
  CHECK(!e.initialised());
  // And after all that, a good init works (with the promotion test on, too).
  bad = p;
  bad.promotion_sigma_ratio = 0.05f;
  CHECK(e.init(s.calibration, bad, s.frame(0), s.refs, s.n) == Status::kOk);
  CHECK(e.init(s.calibration, p, s.frame(0), s.refs, s.n) == Status::kOk);
  CHECK(e.processFrame(s.frame(1)).status == Status::kOk);
}

TEST_CASE("engine: the frame's search budget bounds active search and is shared") {
  static Setup s;
  E& e = Run::engine;
  EngineParams<float> p = syntheticParams<float>(ValidationMethod::kHohct);
  // Each feature may overrun its share by its coarse-to-fine refinement.
  const std::int64_t overrun = ActiveSearchParams<float>::kCoarseKept *
                               (ActiveSearchParams<float>::kMaxStride + 1) *
                               (ActiveSearchParams<float>::kMaxStride + 1);
  // A budget that never binds gives the output of no budget at all.
  Pose<float> unbounded[10];
  p.search.budget_windows = std::int64_t(1) << 40;
  REQUIRE(e.init(s.calibration, p, s.frame(0), s.refs, s.n) == Status::kOk);
  std::int64_t most = 0;
  for (int k = 1; k < 10; ++k) {
    const FrameResult<float> r = e.processFrame(s.frame(k));
    REQUIRE(r.status == Status::kOk);
    unbounded[k] = r.pose;
    most = std::max(most, r.search_windows);
  }
  REQUIRE(most > 0);
  p.search.budget_windows = most;
  REQUIRE(e.init(s.calibration, p, s.frame(0), s.refs, s.n) == Status::kOk);
  for (int k = 1; k < 10; ++k) {
    const FrameResult<float> r = e.processFrame(s.frame(k));
    CHECK(r.pose.r_WC == unbounded[k].r_WC);
    CHECK(r.pose.q_WC == unbounded[k].q_WC);
  }
  // A budget far below what the frames use: every frame stays within it
  // (plus the refinements), fewer features are searched than are visible,
  // and the engine goes on.
  p.search.budget_windows = most / 8;
  REQUIRE(e.init(s.calibration, p, s.frame(0), s.refs, s.n) == Status::kOk);
  int short_frames = 0;
  for (int k = 1; k < 10; ++k) {
    const FrameResult<float> r = e.processFrame(s.frame(k));
    REQUIRE(r.status == Status::kOk);
    CHECK(r.search_windows <= p.search.budget_windows + r.predicted * overrun);
    short_frames += r.searched < r.predicted ? 1 : 0;
  }
  CHECK(short_frames > 0);
  p.search.budget_windows = 0;  // out of range
  CHECK(e.init(s.calibration, p, s.frame(0), s.refs, s.n) == Status::kInvalidArgument);
}
