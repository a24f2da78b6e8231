// Runs the engine over the synthetic camera and scores it against the exact
// ground truth: the harness of the engine tests.
#pragma once

#include <didslam/engine.hpp>
#include <didslam/sim/synthetic_camera.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <new>

namespace didslam::test {

struct RunSummary {
  Status init_status = Status::kOk;
  int frames = 0;
  double rms_error_m = 0;      ///< position error, RMS over the frames
  double final_error_m = 0;
  double max_error_m = 0;
  double path_m = 0;           ///< ground-truth path length
  int max_features = 0;
  int max_candidates = 0;
  long matched = 0, rejected = 0, initialised = 0, removed = 0;
  long r_hist[4] = {0, 0, 0, 0};
  int lost_or_reset = 0;
  std::uint64_t digest = 1469598103934665603ull;  ///< FNV-1a over every output pose
};

inline void hashBytes(std::uint64_t& h, const void* p, std::size_t n) {
  const unsigned char* b = static_cast<const unsigned char*>(p);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= b[i];
    h *= 1099511628211ull;
  }
}

template <typename Cfg>
struct EngineRun {
  using S = typename Cfg::Scalar;
  // Large objects are static members of the harness, never on the stack.
  static std::uint8_t buffer[Cfg::kMaxImageWidth * Cfg::kMaxImageHeight];
  static Engine<Cfg> engine;

  static CameraIntrinsics<S> intrinsicsOf(const sim::SyntheticCamera& cam) {
    return castIntrinsics<S>(cam.intrinsics());
  }

  static int referencesOf(const sim::SyntheticCamera& cam, ReferencePoint<S>* refs) {
    ReferencePoint<double> d[8];
    const int n = cam.referencePoints(d, 8);
    for (int j = 0; j < n; ++j) {
      refs[j].X_W = d[j].X_W.template cast<S>();
      refs[j].uv = d[j].uv.template cast<S>();
    }
    return n;
  }

  /// Opens the camera, starts the engine on its first frame and runs the
  /// rest. `params` as given (the caller sets b_min etc.).
  static RunSummary run(const sim::SyntheticCameraConfig& sc, const EngineParams<S>& params) {
    RunSummary out;
    // The camera holds its scene (textures included): constructed in static
    // storage, not on the stack.
    alignas(sim::SyntheticCamera) static unsigned char storage[sizeof(sim::SyntheticCamera)];
    sim::SyntheticCamera& cam = *new (storage) sim::SyntheticCamera(sc, buffer, sizeof buffer);
    struct Destroy {
      sim::SyntheticCamera& c;
      ~Destroy() { c.~SyntheticCamera(); }
    } destroy{cam};
    Status st = cam.open();
    CameraFormat fmt;
    CameraRequest req;
    req.width = sc.width;
    req.height = sc.height;
    req.fps = sc.fps;
    if (st == Status::kOk) st = cam.configure(req, &fmt);
    if (st == Status::kOk) st = cam.start();
    Frame frame;
    if (st == Status::kOk) st = cam.acquire(0, &frame);
    if (st != Status::kOk) {
      out.init_status = st;
      return out;
    }
    ReferencePoint<S> refs[8];
    const int n = referencesOf(cam, refs);
    out.init_status = engine.init(intrinsicsOf(cam), params, frame, refs, n);
    static_cast<void>(cam.release());
    if (out.init_status != Status::kOk) return out;
    Pose<double> prev;
    static_cast<void>(cam.groundTruth(0, &prev));
    double sum2 = 0;
    while (cam.acquire(0, &frame) == Status::kOk) {
      const FrameResult<S> r = engine.processFrame(frame);
      const int index = int(frame.sequence);
      static_cast<void>(cam.release());
      Pose<double> gt;
      if (r.status != Status::kOk || cam.groundTruth(index, &gt) != Status::kOk) continue;
      const double e = (r.pose.r_WC.template cast<double>() - gt.r_WC).norm();
      sum2 += e * e;
      out.final_error_m = e;
      if (e > out.max_error_m) out.max_error_m = e;
      out.path_m += (gt.r_WC - prev.r_WC).norm();
      prev = gt;
      ++out.frames;
      if (r.features > out.max_features) out.max_features = r.features;
      if (r.candidates > out.max_candidates) out.max_candidates = r.candidates;
      out.matched += r.matched;
      out.rejected += r.rejected;
      out.initialised += r.initialised;
      out.removed += r.removed;
      if (r.matched > 0) ++out.r_hist[r.rejected < 3 ? r.rejected : 3];
      if (r.state == TrackingState::kLost || r.state == TrackingState::kReset) ++out.lost_or_reset;
      hashBytes(out.digest, r.pose.r_WC.data(), sizeof(S) * 3);
      hashBytes(out.digest, r.pose.q_WC.data(), sizeof(S) * 4);
      hashBytes(out.digest, &r.matched, sizeof r.matched);
      hashBytes(out.digest, &r.rejected, sizeof r.rejected);
    }
    out.rms_error_m = out.frames ? std::sqrt(sum2 / out.frames) : 0;
    return out;
  }
};

template <typename Cfg>
std::uint8_t EngineRun<Cfg>::buffer[Cfg::kMaxImageWidth * Cfg::kMaxImageHeight];
template <typename Cfg>
Engine<Cfg> EngineRun<Cfg>::engine;

/// The parameters the synthetic room calls for: a few metres across, so a
/// 5 cm baseline gives the paper's 5° parallax at ~0.6 m.
template <typename S>
EngineParams<S> syntheticParams(ValidationMethod method) {
  EngineParams<S> p;
  p.validator = method;
  p.b_min = S(0.05);
  return p;
}

}  // namespace didslam::test
