// Runs the engine over the synthetic camera and scores it against the exact
// ground truth: the harness of the engine tests.
#pragma once

#include <didslam/engine.hpp>
#include <didslam/frame_loop.hpp>
#include <didslam/sim/engine_params.hpp>
#include <didslam/sim/synthetic_camera.hpp>

#include <Eigen/Cholesky>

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
  /// The position's NEES, e^T P_rr^-1 e (3 degrees of freedom: 3 on average
  /// for a consistent filter), summed over the frames.
  double nees_sum = 0;
  int max_features = 0;
  int max_candidates = 0;
  long matched = 0, rejected = 0, initialised = 0, removed = 0;
  int max_initialised = 0;     ///< most candidates promoted in one frame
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

/// Scores one engine's output frame by frame against the ground truth.
template <typename S>
void score(const FrameResult<S>& r, const Pose<double>& gt, double* sum2, Pose<double>* prev,
           RunSummary* out) {
  const double e = (r.pose.r_WC.template cast<double>() - gt.r_WC).norm();
  *sum2 += e * e;
  const Eigen::Vector3d e_r = r.pose.r_WC.template cast<double>() - gt.r_WC;
  const Eigen::Matrix3d P_rr =
      r.pose_covariance.template topLeftCorner<3, 3>().template cast<double>();
  out->nees_sum += e_r.dot(P_rr.ldlt().solve(e_r));
  out->final_error_m = e;
  if (e > out->max_error_m) out->max_error_m = e;
  out->path_m += (gt.r_WC - prev->r_WC).norm();
  *prev = gt;
  ++out->frames;
  if (r.features > out->max_features) out->max_features = r.features;
  if (r.candidates > out->max_candidates) out->max_candidates = r.candidates;
  out->matched += r.matched;
  out->rejected += r.rejected;
  out->initialised += r.initialised;
  if (r.initialised > out->max_initialised) out->max_initialised = r.initialised;
  out->removed += r.removed;
  if (r.matched > 0) ++out->r_hist[r.rejected < 3 ? r.rejected : 3];
  if (r.state == TrackingState::kLost || r.state == TrackingState::kReset) ++out->lost_or_reset;
  hashBytes(out->digest, r.pose.r_WC.data(), sizeof(S) * 3);
  hashBytes(out->digest, r.pose.q_WC.data(), sizeof(S) * 4);
  hashBytes(out->digest, &r.matched, sizeof r.matched);
  hashBytes(out->digest, &r.rejected, sizeof r.rejected);
}

template <typename Cfg>
struct EngineRun {
  using S = typename Cfg::Scalar;
  /// Engines run side by side on one rendering (runSideBySide).
  static constexpr int kMaxEngines = 2;
  // Large objects are static members of the harness, never on the stack.
  static std::uint8_t buffer[Cfg::kMaxImageWidth * Cfg::kMaxImageHeight];
  static Engine<Cfg> engines[kMaxEngines];
  static Engine<Cfg>& engine;  ///< engines[0], for the tests that drive one by hand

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
    runSideBySide(sc, &params, 1, &out);
    return out;
  }

  /// The engines of one side-by-side run as runFrameLoop's engine: each
  /// frame goes to every engine whose metric start succeeded.
  struct Engines {
    struct Results {
      FrameResult<S> r[kMaxEngines];
    };
    int n = 0;
    const RunSummary* out = nullptr;  ///< init_status of each engine
    Results processFrame(const Frame& frame) {
      Results res;
      for (int k = 0; k < n; ++k)
        if (out[k].init_status == Status::kOk) res.r[k] = engines[k].processFrame(frame);
      return res;
    }
  };

  /// runFrameLoop's sink: the metric start of every engine, then each
  /// frame's results scored against the ground truth.
  struct Scoring {
    const sim::SyntheticCamera& cam;
    const EngineParams<S>* params;
    int n;
    RunSummary* out;
    Pose<double> prev[kMaxEngines] = {};
    double sum2[kMaxEngines] = {};

    Status init(const Frame& frame) {
      ReferencePoint<S> refs[8];
      const int n_refs = referencesOf(cam, refs);
      Status any = Status::kBadState;
      for (int k = 0; k < n; ++k) {
        out[k].init_status = engines[k].init(intrinsicsOf(cam), params[k], frame, refs, n_refs);
        if (out[k].init_status == Status::kOk) any = Status::kOk;
      }
      Pose<double> first;
      static_cast<void>(cam.groundTruth(0, &first));
      for (int k = 0; k < n; ++k) prev[k] = first;
      return any;
    }
    bool acquireFailed(Status) { return false; }  // the synthetic camera fails only at its end
    bool wantFrame() const { return true; }
    void processed(const Frame& frame, const typename Engines::Results& res) {
      Pose<double> gt;
      if (cam.groundTruth(int(frame.sequence), &gt) != Status::kOk) return;
      for (int k = 0; k < n; ++k)
        if (out[k].init_status == Status::kOk && res.r[k].status == Status::kOk)
          score(res.r[k], gt, &sum2[k], &prev[k], &out[k]);
    }
  };

  /// n (1..kMaxEngines) engines, engine k with params[k], each given every
  /// frame of ONE rendering of the sequence: the synthetic camera costs ~90 %
  /// of a run, and the engines share nothing but the frames, so each
  /// out[k] equals what run(sc, params[k]) gives.
  static void runSideBySide(const sim::SyntheticCameraConfig& sc, const EngineParams<S>* params, int n,
                            RunSummary* out) {
    for (int k = 0; k < n; ++k) out[k] = RunSummary{};
    // The camera holds its scene (textures included): constructed in static
    // storage, not on the stack.
    alignas(sim::SyntheticCamera) static unsigned char storage[sizeof(sim::SyntheticCamera)];
    sim::SyntheticCamera& cam = *new (storage) sim::SyntheticCamera(sc, buffer, sizeof buffer);
    struct Destroy {
      sim::SyntheticCamera& c;
      ~Destroy() { c.~SyntheticCamera(); }
    } destroy{cam};
    if (n < 1 || n > kMaxEngines) {
      for (int k = 0; k < n; ++k) out[k].init_status = Status::kInvalidArgument;
      return;
    }
    Status st = cam.open();
    CameraFormat fmt;
    CameraRequest req;
    req.width = sc.width;
    req.height = sc.height;
    req.fps = sc.fps;
    if (st == Status::kOk) st = cam.configure(req, &fmt);
    if (st == Status::kOk) st = cam.start();
    if (st != Status::kOk) {
      for (int k = 0; k < n; ++k) out[k].init_status = st;
      return;
    }
    Engines side_by_side{n, out};
    Scoring scoring{cam, params, n, out};
    const FrameLoopOutcome end = runFrameLoop(cam, side_by_side, scoring, 0);
    if (end.end == FrameLoopEnd::kNoFirstFrame)
      for (int k = 0; k < n; ++k) out[k].init_status = end.status;
    for (int k = 0; k < n; ++k) out[k].rms_error_m = out[k].frames ? std::sqrt(scoring.sum2[k] / out[k].frames) : 0;
  }
};

template <typename Cfg>
std::uint8_t EngineRun<Cfg>::buffer[Cfg::kMaxImageWidth * Cfg::kMaxImageHeight];
template <typename Cfg>
Engine<Cfg> EngineRun<Cfg>::engines[EngineRun<Cfg>::kMaxEngines];
template <typename Cfg>
Engine<Cfg>& EngineRun<Cfg>::engine = EngineRun<Cfg>::engines[0];

/// The synthetic camera's parameters (sim/engine_params.hpp) with `method`.
template <typename S>
EngineParams<S> syntheticParams(ValidationMethod method) {
  EngineParams<S> p = sim::syntheticEngineParams<S>();
  p.validator = method;
  return p;
}

}  // namespace didslam::test
