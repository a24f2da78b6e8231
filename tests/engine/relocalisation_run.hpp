// Lost and found on the synthetic camera (SPEC §8a): one rendering, two
// engines — one given the clean frames, one the disturbed (covered, blank,
// frozen, another scene) — each scored on the frames whose pose is a
// measurement.
// The harness of the relocalisation and no-heap tests.
#pragma once

#include "engine/engine_run.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <new>
#include <string>

namespace didslam::test::relocalisation {

using Cfg = ConfigF;
using S = float;
using Run = EngineRun<Cfg>;

/// What happens to the frames [start, start + frames) of the disturbed run.
enum class Disturbance { kNone, kCover, kBlank, kFreeze, kOtherScene };

struct Scenario {
  Disturbance kind = Disturbance::kNone;
  int start = 0;
  int frames = 0;
};

/// One engine's run, scored on the frames whose pose is a measurement (not
/// lost): the trajectory.tum of `didslam run`.
struct Outcome {
  Status init = Status::kBadState;
  int processed = 0;
  int lost_frames = 0;
  int first_lost = -1;        ///< first frame reported lost
  int relocalised_at = -1;    ///< last frame reported relocalised
  int relocalisations = 0;
  double rms_m = 0;           ///< position error over the frames not lost
  std::uint64_t digest = 1469598103934665603ull;
};

inline std::uint8_t g_black[Cfg::kMaxImageWidth * Cfg::kMaxImageHeight];
inline std::uint8_t g_grey[Cfg::kMaxImageWidth * Cfg::kMaxImageHeight];
inline std::uint8_t g_frozen[Cfg::kMaxImageWidth * Cfg::kMaxImageHeight];
inline std::uint8_t g_other_buffer[Cfg::kMaxImageWidth * Cfg::kMaxImageHeight];

inline bool startCamera(sim::SyntheticCamera& cam, const sim::SyntheticCameraConfig& sc) {
  CameraFormat fmt;
  CameraRequest req;
  req.width = sc.width;
  req.height = sc.height;
  req.fps = sc.fps;
  return cam.open() == Status::kOk && cam.configure(req, &fmt) == Status::kOk &&
         cam.start() == Status::kOk;
}

/// Runs engine 0 on the clean frames and engine 1 on the disturbed ones of
/// one rendering (the shake, which moves the camera itself, is in sc).
inline void runPair(const sim::SyntheticCameraConfig& sc, const Scenario& sn, Outcome* clean,
             Outcome* disturbed) {
  const EngineParams<S> params = sim::syntheticEngineParams<S>();
  alignas(sim::SyntheticCamera) static unsigned char storage[sizeof(sim::SyntheticCamera)];
  alignas(sim::SyntheticCamera) static unsigned char other_storage[sizeof(sim::SyntheticCamera)];
  sim::SyntheticCamera& cam = *new (storage) sim::SyntheticCamera(sc, Run::buffer, sizeof Run::buffer);
  // The other scene: the same kind of room and texture, another seed.
  sim::SyntheticCameraConfig other_sc = sc;
  other_sc.seed = sc.seed + 1000;
  sim::SyntheticCamera& other =
      *new (other_storage) sim::SyntheticCamera(other_sc, g_other_buffer, sizeof g_other_buffer);
  REQUIRE(startCamera(cam, sc));
  REQUIRE(startCamera(other, other_sc));
  std::memset(g_black, 0, sizeof g_black);
  std::memset(g_grey, 128, sizeof g_grey);
  Outcome* out[2] = {clean, disturbed};
  double sum2[2] = {0, 0};
  int scored[2] = {0, 0};
  for (int index = 0;; ++index) {
    Frame frame, other_frame;
    if (cam.acquire(0, &frame) != Status::kOk) break;
    REQUIRE(other.acquire(0, &other_frame) == Status::kOk);
    Pose<double> gt;
    REQUIRE(cam.groundTruth(index, &gt) == Status::kOk);
    Frame seen = frame;
    if (index == sn.start - 1)  // the last good image, which a freeze repeats
      std::memcpy(g_frozen, frame.image.data, std::size_t(frame.image.stride) * frame.image.height);
    if (index >= sn.start && index < sn.start + sn.frames) {
      if (sn.kind == Disturbance::kCover) seen.image.data = g_black;
      if (sn.kind == Disturbance::kBlank) seen.image.data = g_grey;
      if (sn.kind == Disturbance::kFreeze) seen.image.data = g_frozen;
      if (sn.kind == Disturbance::kOtherScene) seen.image = other_frame.image;
    }
    for (int k = 0; k < 2; ++k) {
      if (out[k] == nullptr) continue;
      const Frame& f = k == 0 ? frame : seen;
      if (index == 0) {
        ReferencePoint<S> refs[8];
        const int n = Run::referencesOf(cam, refs);
        out[k]->init = Run::engines[k].init(Run::intrinsicsOf(cam), params, f, refs, n);
        continue;
      }
      if (out[k]->init != Status::kOk) continue;
      const FrameResult<S> r = Run::engines[k].processFrame(f);
      REQUIRE(r.status == Status::kOk);
      Outcome& o = *out[k];
      ++o.processed;
      hashBytes(o.digest, r.pose.r_WC.data(), sizeof(S) * 3);
      hashBytes(o.digest, r.pose.q_WC.data(), sizeof(S) * 4);
      hashBytes(o.digest, &r.state, sizeof r.state);
      if (r.state == TrackingState::kLost) {
        ++o.lost_frames;
        if (o.first_lost < 0) o.first_lost = index;
        continue;
      }
      if (r.state == TrackingState::kRelocalised) {
        o.relocalised_at = index;
        ++o.relocalisations;
      }
      const double e = (r.pose.r_WC.cast<double>() - gt.r_WC).norm();
      sum2[k] += e * e;
      ++scored[k];
    }
    REQUIRE(cam.release() == Status::kOk);
    REQUIRE(other.release() == Status::kOk);
  }
  for (int k = 0; k < 2; ++k)
    if (out[k] && scored[k] > 0) out[k]->rms_m = std::sqrt(sum2[k] / scored[k]);
  other.~SyntheticCamera();
  cam.~SyntheticCamera();
}

inline sim::SyntheticCameraConfig rail(int frames) {
  sim::SyntheticCameraConfig c;
  c.frame_count = frames;
  c.noise_sigma = 2.0;
  return c;
}

inline void report(const char* what, const Outcome& clean, const Outcome& o) {
  MESSAGE(std::string(what) << ": clean ATE " << clean.rms_m << " m, disturbed " << o.rms_m << " m over the "
               << (o.processed - o.lost_frames) << " frames not lost; first lost " << o.first_lost
               << ", relocalised at " << o.relocalised_at << " (" << o.relocalisations
               << " times), " << o.lost_frames << " frames lost");
}


}  // namespace didslam::test::relocalisation
