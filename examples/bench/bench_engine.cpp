// didslam_bench_engine: the engine on the synthetic rail sequence (424x240,
// N_max 32) — per-stage mean, sd and max time per frame, the mean number of
// features, instructions per frame under callgrind, and the per-frame cost of
// the first and last thousand of 20 000 frames (constant cost, SPEC §8).
//
//   didslam_bench_engine [--frames N]        times
//   valgrind --tool=callgrind --instr-atstart=no --callgrind-out-file=cg.out \
//     didslam_bench_engine --callgrind cg.out  instructions per processFrame
//   valgrind --tool=callgrind --instr-atstart=no --callgrind-out-file=cg.prof \
//     didslam_bench_engine --profile            one profile of all processFrame
//                                               calls, for callgrind_annotate
//
// Rendering is not the engine's cost: only processFrame is measured. Under
// callgrind, instrumentation is switched on around each processFrame and the
// counters are dumped per frame and read back, so mean and worst frame are
// exact instruction counts.
//
// The 20 000-frame run replays one rendered period of the rail (10 s = 150
// frames: the rail is periodic, which the program checks against the ground
// truth) with ever-increasing time stamps, so the engine sees an endless back-
// and-forth without 20 000 renders.
#include <didslam/engine.hpp>
#include <didslam/frame_loop.hpp>
#include <didslam/sim/engine_params.hpp>
#include <didslam/sim/synthetic_camera.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "callgrind_counter.hpp"

using namespace didslam;

namespace {

using Cfg = ConfigF;
using S = Cfg::Scalar;

const char* g_callgrind_out = nullptr;
bool g_profile = false;

std::int64_t steadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

struct Stat {
  double sum = 0, sum2 = 0, max = 0;
  long n = 0;
  void add(double v) {
    sum += v;
    sum2 += v * v;
    max = std::max(max, v);
    ++n;
  }
  double mean() const { return n ? sum / n : 0; }
  double sd() const { return n ? std::sqrt(std::max(0.0, sum2 / n - mean() * mean())) : 0; }
};

constexpr int kPeriod = 150;  // frames in one 10 s rail period at 15 fps
constexpr int kW = 424, kH = 240;
std::uint8_t g_frames[kPeriod + 1][kW * kH];
std::int64_t g_times[kPeriod + 1];
std::uint8_t g_buffer[kW * kH];
Engine<Cfg> g_engine;

// What every run starts the engine with (the metric start of frame 0).
struct Start {
  CameraIntrinsics<S> intrinsics;
  EngineParams<S> params;
  ReferencePoint<S> refs[4];
  int n = 0;
  bool periodic = false;  ///< the rendered period closes exactly
} g_start;

// Frame k of the endless rail: image k mod period, time continued.
Frame frameAt(long k) {
  Frame f;
  f.image = GreyImageView{g_frames[k % kPeriod], kW, kH, kW};
  f.timestamp_ns = g_times[k % kPeriod] + (k / kPeriod) * (g_times[kPeriod] - g_times[0]);
  f.sequence = std::uint32_t(k);
  return f;
}

// The rendered period replayed as a frame source: frames 0 .. end-1.
struct RailReplay {
  long end = 0;
  long next = 0;
  Status acquire(int, Frame* f) {
    if (next >= end) return Status::kEndOfStream;
    *f = frameAt(next++);
    return Status::kOk;
  }
  Status release() { return Status::kOk; }
};

// runFrameLoop's sink of every run: the metric start, then on_frame(result)
// for each frame until one fails (the run then fails).
template <typename OnFrame>
struct BenchSink {
  OnFrame on_frame;
  bool failed = false;
  Status init(const Frame& f) {
    return g_engine.init(g_start.intrinsics, g_start.params, f, g_start.refs, g_start.n);
  }
  bool acquireFailed(Status) { return false; }
  bool wantFrame() const { return !failed; }
  template <typename Result>
  void processed(const Frame&, const Result& r) {
    failed = r.status != Status::kOk || !on_frame(r);
  }
};

// The engine over frames 0 .. frames-1 (frame 0 the metric start); false
// when the start or a frame failed.
template <typename EngineT, typename OnFrame>
bool runRail(EngineT& engine, long frames, OnFrame on_frame) {
  RailReplay replay{frames};
  BenchSink<OnFrame> sink{on_frame};
  const FrameLoopOutcome end = runFrameLoop(replay, engine, sink, 0);
  if (end.end == FrameLoopEnd::kInitFailed) std::fprintf(stderr, "bench: engine init failed\n");
  return end.end == FrameLoopEnd::kEndOfStream && !sink.failed;
}

// The engine with callgrind's instrumentation on around processFrame only.
struct ProfiledEngine {
  FrameResult<S> processFrame(const Frame& f) {
    CALLGRIND_START_INSTRUMENTATION;
    const FrameResult<S> r = g_engine.processFrame(f);
    CALLGRIND_STOP_INSTRUMENTATION;
    return r;
  }
};

// The engine with each processFrame's exact instruction count.
struct CountedEngine {
  bench::CallgrindCounter& counter;
  long long instructions = -1;  ///< of the last frame, -1 unreadable
  FrameResult<S> processFrame(const Frame& f) {
    FrameResult<S> r;
    instructions = counter.count([&] { r = g_engine.processFrame(f); }, true);
    return r;
  }
};

// Renders one period of the rail and takes the metric start's inputs.
bool renderPeriod() {
  sim::SyntheticCameraConfig sc;
  sc.frame_count = kPeriod + 1;
  sc.noise_sigma = 0.0;  // exact images, so one period replays exactly
  static sim::SyntheticCamera cam(sc, g_buffer, sizeof g_buffer);
  CameraFormat fmt;
  if (cam.open() != Status::kOk || cam.configure(CameraRequest{}, &fmt) != Status::kOk ||
      cam.start() != Status::kOk)
    return false;
  for (int k = 0; k <= kPeriod; ++k) {
    Frame f;
    if (cam.acquire(0, &f) != Status::kOk) return false;
    std::memcpy(g_frames[k], f.image.data, sizeof g_frames[k]);
    g_times[k] = f.timestamp_ns;
    if (cam.release() != Status::kOk) return false;
  }
  Pose<double> p0, pT;
  static_cast<void>(cam.groundTruth(0, &p0));
  static_cast<void>(cam.groundTruth(kPeriod, &pT));
  g_start.periodic = (p0.r_WC - pT.r_WC).norm() < 1e-9 && (p0.q_WC - pT.q_WC).norm() < 1e-9 &&
                     std::memcmp(g_frames[0], g_frames[kPeriod], sizeof g_frames[0]) == 0;
  ReferencePoint<double> rd[4];
  g_start.n = cam.referencePoints(rd, 4);
  for (int j = 0; j < g_start.n; ++j) {
    g_start.refs[j].X_W = rd[j].X_W.cast<S>();
    g_start.refs[j].uv = rd[j].uv.cast<S>();
  }
  g_start.intrinsics = castIntrinsics<S>(cam.intrinsics());
  return true;
}

// --profile: one callgrind profile of all processFrame calls.
int profileRun(long frames) {
  if (!RUNNING_ON_VALGRIND) {
    std::fprintf(stderr, "--profile: run me under valgrind --tool=callgrind --instr-atstart=no\n");
    return 2;
  }
  ProfiledEngine engine;
  if (!runRail(engine, frames, [](const FrameResult<S>&) { return true; })) return 1;
  std::printf("profiled %ld frames\n", frames - 1);
  return 0;
}

// --callgrind: instructions per processFrame, mean and worst.
int callgrindRun(bench::CallgrindCounter& counter, long frames) {
  CountedEngine engine{counter};
  Stat ir;
  const bool ok = runRail(engine, frames, [&](const FrameResult<S>&) {
    if (engine.instructions < 0) return false;
    ir.add(double(engine.instructions));
    return true;
  });
  if (!ok) return 1;
  std::printf("instructions per processFrame over %ld frames: mean %.0f, sd %.0f, max %.0f\n", ir.n,
              ir.mean(), ir.sd(), ir.max);
  return 0;
}

// Per-stage times over the frames.
bool stageRun(long frames) {
  Stat st[8], feat;
  const char* names[8] = {"prediction", "measurement prediction", "active search", "validation",
                          "update", "detection + tracking", "DI-D promotion", "total"};
  const bool ok = runRail(g_engine, frames, [&](const FrameResult<S>& r) {
    const double v[8] = {r.times.prediction_us, r.times.measurement_us, r.times.search_us,
                         r.times.validation_us, r.times.update_us, r.times.detection_us,
                         r.times.promotion_us, r.times.total_us};
    for (int i = 0; i < 8; ++i) st[i].add(v[i]);
    feat.add(r.features);
    return true;
  });
  if (!ok) return false;
  std::printf("per-stage time per frame over %ld frames (us; this shared machine is noisy):\n", st[7].n);
  std::printf("%-24s %9s %9s %9s\n", "stage", "mean", "sd", "max");
  for (int i = 0; i < 8; ++i)
    std::printf("%-24s %9.1f %9.1f %9.1f\n", names[i], st[i].mean(), st[i].sd(), st[i].max);
  std::printf("mean features in the state: %.1f\n", feat.mean());
  return true;
}

// Constant cost: 20 000 frames, first and last thousand.
bool longRun() {
  Stat first, last, first_f, last_f;
  const long kLong = 20000;
  long k = 0;
  const bool ok = runRail(g_engine, kLong + 1, [&](const FrameResult<S>& r) {
    if (++k <= 1000) {
      first.add(r.times.total_us);
      first_f.add(r.features);
    } else if (k > kLong - 1000) {
      last.add(r.times.total_us);
      last_f.add(r.features);
    }
    return true;
  });
  if (!ok) return false;
  std::printf("20000 frames: first 1000 %.1f +- %.1f us/frame (%.1f features), last 1000 %.1f +- %.1f "
              "us/frame (%.1f features), ratio last/first %.3f\n",
              first.mean(), first.sd(), first_f.mean(), last.mean(), last.sd(), last_f.mean(),
              last.mean() / first.mean());
  return true;
}

// false on bad usage (the usage printed).
bool parseArgs(int argc, char** argv, long* frames) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--callgrind") == 0 && i + 1 < argc) {
      g_callgrind_out = argv[++i];
    } else if (std::strcmp(argv[i], "--profile") == 0) {
      g_profile = true;
    } else if (std::strcmp(argv[i], "--frames") == 0 && i + 1 < argc) {
      *frames = std::strtol(argv[++i], nullptr, 10);
      if (*frames < 2 || *frames > 100000) *frames = 300;
    } else {
      std::fprintf(stderr, "usage: didslam_bench_engine [--frames N] [--callgrind FILE | --profile]\n");
      return false;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  long frames = 300;
  if (!parseArgs(argc, argv, &frames)) return 2;
  bench::CallgrindCounter counter(g_callgrind_out);
  if (g_callgrind_out && !counter.active()) {
    std::fprintf(stderr, "--callgrind: run me under valgrind --tool=callgrind --instr-atstart=no "
                         "--callgrind-out-file=%s\n", g_callgrind_out);
    return 2;
  }
  if (!renderPeriod()) return 1;
  g_start.params = sim::syntheticEngineParams<S>();  // as didslam run
  g_start.params.clock_ns = g_callgrind_out || g_profile ? nullptr : steadyNs;
  std::printf("didslam engine, synthetic rail %dx%d, N_max %d, validator %s, sizeof Engine<float> = %zu B%s\n",
              kW, kH, Cfg::kMaxFeatures, toString(g_start.params.validator), sizeof(Engine<Cfg>),
              g_start.periodic ? "" : " (WARNING: the rail is not exactly periodic here)");
  if (g_profile) return profileRun(frames);
  if (g_callgrind_out) return callgrindRun(counter, frames);
  return stageRun(frames) && longRun() ? 0 : 1;
}
