// The didslam firmware: the real engine (didslam::core, unchanged) running
// bare metal on a Cortex-M with a fixed memory budget, fed by a camera port
// over a DMA frame buffer, with the frames rendered on the target itself by
// the synthetic camera. It prints every frame's pose and match counts and, at
// the end, the position error against the exact ground truth and the
// footprint, then exits 0 only if the run met every bound (README.md).
// Each processFrame runs between two reads of the board's timer, which under
// qemu's -icount shift=0 counts instructions (instruction_counter.hpp): the
// frame lines and a closing line give instructions per frame, beside a loop
// of a known instruction count measured the same way.
//
// The microcontroller configuration: float, N_max 16, 320x240 grey frames.
// Everything large is a static object, so the linker places it and its size
// is known before the program runs; nothing is allocated (heap_stub.cmake).
#include <didslam/engine.hpp>
#include <didslam/frame_loop.hpp>
#include <didslam/sim/engine_params.hpp>
#include <didslam/sim/synthetic_camera.hpp>
#include <didslam/sinks.hpp>

#include <cmath>
#include <cstdint>

#include "console_line.hpp"
#include "frame_buffer_camera.hpp"
#include "instruction_counter.hpp"
#include "semihosting.hpp"
#include "simulated_camera_dma.hpp"
#include "stack_watermark.hpp"

using namespace didslam;
using namespace didslam::firmware;

extern "C" {
// From mps2.ld, for the image size the firmware reports about itself.
extern std::uint32_t __data_start[];
extern std::uint32_t __data_end[];
extern std::uint32_t __data_load[];
extern std::uint32_t __bss_start__[];
extern std::uint32_t __bss_end__[];
}

namespace {

using Cfg = ConfigF;
using S = Cfg::Scalar;

// ---- The run ----
constexpr int kWidth = 320;
constexpr int kHeight = 240;
constexpr double kFps = 15.0;
/// Frames the sensor delivers, the engine's first (init) frame included:
/// ten seconds, one full back-and-forth of the 1 m rail.
constexpr int kFrames = 151;
/// The bad input, mid-run (issue 6 "Bad input"): a short DMA transfer
/// (half the rows: the wrong size) and an all-black frame.
constexpr std::uint32_t kShortTransferFrame = 50;
constexpr std::uint32_t kBlackFrame = 90;
constexpr double kNoiseSigma = 2.0;  ///< grey levels, as the engine's own tests
/// Iterations of the calibration loop: 10 M instructions, a frame's order.
constexpr std::uint32_t kCalibrationIterations = 2'500'000u;

// ---- The bounds ----
/// Frames the engine must process besides the init frame.
constexpr int kMinProcessedFrames = 100;
/// Position error RMS and maximum as fractions of the ground-truth path:
/// issue 15's 2 % RMS, and twice that at worst. Measured on the Cortex-M7
/// and M4 alike: RMS 24.3 mm (1.2 % of the 2.0 m path), max 55.7 mm
/// (2.8 %). It was 114.0 / 166.4 mm (5.7 / 8.3 %) while DI-D promoted
/// nothing for the first ~20 frames (the marker's four corners alone, the
/// candidates lost before they reached their parallax); the motion-predicted
/// candidate tracking and the inverse-depth prior of the real-video work
/// fixed that cause. A diverging or lost filter is off by metres.
constexpr double kRmsFractionOfPath = 0.02;
constexpr double kMaxFractionOfPath = 0.04;
/// Frames after the black frame by which tracking must have recovered
/// (a frame with accepted matches).
constexpr std::uint32_t kRecoveryFrames = 5;
/// RAM budget of engine + frame buffer + stack, and flash budget of the image.
constexpr std::uint32_t kRamBudgetBytes = 256u * 1024u;
constexpr std::uint32_t kFlashBudgetBytes = 256u * 1024u;

static_assert(kWidth <= Cfg::kMaxImageWidth && kHeight <= Cfg::kMaxImageHeight,
              "the frame does not fit the build's maximum image");

sim::SyntheticCameraConfig sensorConfig() {
  sim::SyntheticCameraConfig c;
  c.width = kWidth;
  c.height = kHeight;
  c.fps = kFps;
  c.frame_count = kFrames;
  c.trajectory = sim::TrajectoryKind::kRail;
  c.noise_sigma = kNoiseSigma;
  c.seed = 1;
  return c;
}

// The statically allocated objects: the DMA frame buffer, the engine, the
// camera port and the simulated sensor that fills the buffer.
std::uint8_t g_frame_buffer[kWidth * kHeight];
Engine<Cfg> g_engine;
FrameBufferCamera g_camera(g_frame_buffer, kWidth, kHeight, kFps);
SimulatedCameraDma g_dma(sensorConfig(), g_frame_buffer, sizeof g_frame_buffer);

std::uintptr_t address(const void* p) { return reinterpret_cast<std::uintptr_t>(p); }

// As the host's synthetic run (sim/engine_params.hpp), with the emulated
// clock for the per-stage times (instruction_counter.hpp): the clock changes
// no decision of the engine, only FrameResult::times.
EngineParams<S> engineParams() {
  EngineParams<S> p = sim::syntheticEngineParams<S>();
  p.clock_ns = &emulatedClockNs;
  return p;
}

// Ground truth of a frame from its time stamp (the port numbers transfers,
// the sensor numbers frames: the time stamp is what both agree on).
int sensorIndex(std::int64_t timestamp_ns) {
  return static_cast<int>(std::llround(double(timestamp_ns) * kFps * 1e-9));
}

void printFrame(const Frame& frame, const FrameResult<S>& r, double error_m, std::uint64_t instructions) {
  ConsoleLine line;
  line.text("frame ").integer(static_cast<long>(frame.sequence)).text(" ");
  if (r.status != Status::kOk) {
    line.text("refused: ")
        .text(toString(r.status))
        .text(" (")
        .integer(frame.image.width)
        .text("x")
        .integer(frame.image.height)
        .text(" frame) instructions ")
        .fixed(double(instructions), 0)
        .print();
    return;
  }
  line.text(toString(r.state))
      .text(" r_WC ")
      .fixed(double(r.pose.r_WC.x()), 4)
      .text(" ")
      .fixed(double(r.pose.r_WC.y()), 4)
      .text(" ")
      .fixed(double(r.pose.r_WC.z()), 4)
      .text(" q_WC ")
      .fixed(double(r.pose.q_WC(0)), 4)
      .text(" ")
      .fixed(double(r.pose.q_WC(1)), 4)
      .text(" ")
      .fixed(double(r.pose.q_WC(2)), 4)
      .text(" ")
      .fixed(double(r.pose.q_WC(3)), 4)
      .text(" matched ")
      .integer(r.matched)
      .text(" rejected ")
      .integer(r.rejected)
      .text(" features ")
      .integer(r.features)
      .text(" candidates ")
      .integer(r.candidates)
      .text(" error_mm ")
      .fixed(1e3 * error_m, 1)
      .text(" instructions ")
      .fixed(double(instructions), 0)
      .print();
}

struct RunStats {
  int processed = 0;           ///< frames processed after the init frame
  int refused = 0;
  int lost_or_reset = 0;
  double sum_err2 = 0, max_err = 0, final_err = 0;
  Status short_transfer_status = Status::kOk;  ///< the engine's answer to it
  bool short_transfer_seen = false;
  bool black_seen = false;
  int black_matched = -1;
  TrackingState black_state = TrackingState::kOk;
  std::int64_t recovered_at = -1;  ///< first frame after the black one with accepted matches
};

// One failed bound: print why, remember that the run failed.
bool g_failed = false;
void fail(const char* what, double value, double bound) {
  g_failed = true;
  ConsoleLine().text("bound missed: ").text(what).text(" ").fixed(value, 4).text(" (bound ").fixed(bound, 4).text(")").print();
}

void printBanner() {
  ConsoleLine()
      .text("didslam firmware: ")
#if defined(__ARM_FP) && (__ARM_FP & 8)
      .text("FPU with double precision")
#elif defined(__ARM_FP)
      .text("FPU single precision only (double in software)")
#else
      .text("no FPU")
#endif
      .text("; engine float, N_max ")
      .integer(Cfg::kMaxFeatures)
      .text(", M_max ")
      .integer(Cfg::kMaxPairs)
      .text(", candidates ")
      .integer(Cfg::kMaxCandidates)
      .text(", frame ")
      .integer(kWidth)
      .text("x")
      .integer(kHeight)
      .text(" at ")
      .fixed(kFps, 0)
      .text(" fps, ")
      .integer(kFrames)
      .text(" frames")
      .print();
}

Status startCamera() {
  Status st = g_dma.open();
  if (st == Status::kOk) st = g_camera.open();
  CameraFormat format;
  if (st == Status::kOk) st = g_camera.configure(CameraRequest{kWidth, kHeight, kFps}, &format);
  if (st == Status::kOk) st = g_camera.start();
  return st;
}

// The engine as runFrameLoop sees it: each processFrame between two reads of
// the tick timer, in instructions (instruction_counter.hpp). The timed span
// is the call alone: rendering (the DMA) and printing are outside it.
struct CountedEngine {
  InstructionStats tracked;  ///< frames the engine processed (status kOk)
  std::uint64_t last = 0;    ///< the latest frame's instructions
  FrameResult<S> processFrame(const Frame& frame) {
    const std::uint32_t t0 = tickTimerNow();
    FrameResult<S> r = g_engine.processFrame(frame);
    const std::uint32_t t1 = tickTimerNow();
    last = std::uint64_t(ticksBetween(t0, t1)) * kInstructionsPerTick;
    if (r.status == Status::kOk) tracked.add(last, frame.sequence);
    return r;
  }
};
CountedEngine g_counted;

// The camera port as runFrameLoop's source: before each acquire the
// simulated sensor transfers the next frame into the buffer, with the run's
// faults at their frames.
struct DmaFedCamera {
  std::uint32_t next = 0;  ///< the port's number of the next frame
  Status acquire(int timeout_ms, Frame* frame) {
    const DmaFault fault = next == kShortTransferFrame ? DmaFault::kShortTransfer
                           : next == kBlackFrame       ? DmaFault::kBlackFrame
                                                       : DmaFault::kNone;
    Status st = g_dma.deliver(g_camera, fault);
    if (st == Status::kOk) st = g_camera.acquire(timeout_ms, frame);
    if (st == Status::kOk) next = frame->sequence + 1;
    return st;
  }
  Status release() { return g_camera.release(); }
};

/// Sums of the engine's stage times (FrameResult::times), microseconds of
/// the emulated clock (thousands of instructions under -icount shift=0).
struct StageSums {
  double prediction = 0, measurement = 0, search = 0, validation = 0, update = 0, detection = 0,
         promotion = 0, total = 0;
};

// runFrameLoop's sink: the metric start from the marker's four corners,
// then each frame printed and scored against the ground truth.
struct Scoring {
  RunStats s;
  std::uint64_t init_instructions = 0;  ///< Engine::init on the first frame
  StageSums stage_sum_us;               ///< the engine's stage times over the frames processed

  Status init(const Frame& frame) {
    ReferencePoint<double> refs_d[4];
    ReferencePoint<S> refs[4];
    const int n_refs = g_dma.sensor().referencePoints(refs_d, 4);
    for (int j = 0; j < n_refs; ++j) {
      refs[j].X_W = refs_d[j].X_W.cast<S>();
      refs[j].uv = refs_d[j].uv.cast<S>();
    }
    const std::uint32_t t0 = tickTimerNow();
    const Status st =
        g_engine.init(castIntrinsics<S>(g_dma.sensor().intrinsics()), engineParams(), frame, refs, n_refs);
    init_instructions = std::uint64_t(ticksBetween(t0, tickTimerNow())) * kInstructionsPerTick;
    if (st == Status::kOk)
      ConsoleLine().text("frame 0 init: metric start from ").integer(n_refs).text(" reference points").print();
    return st;
  }
  bool acquireFailed(Status) { return false; }  // every fault here is the engine's to refuse
  bool wantFrame() const { return true; }
  void processed(const Frame& frame, const FrameResult<S>& r) {
    double error_m = 0;
    if (r.status == Status::kOk) {
      Pose<double> gt;
      if (g_dma.sensor().groundTruth(sensorIndex(frame.timestamp_ns), &gt) == Status::kOk) {
        error_m = (r.pose.r_WC.cast<double>() - gt.r_WC).norm();
        s.sum_err2 += error_m * error_m;
        if (error_m > s.max_err) s.max_err = error_m;
        s.final_err = error_m;
        ++s.processed;
        addStageTimes(r.times);
      }
      if (r.state == TrackingState::kLost || r.state == TrackingState::kReset) ++s.lost_or_reset;
    } else {
      ++s.refused;
      // The application's own warnings go through the same replaceable sink.
      logSink(LogLevel::kWarning, "engine refused a frame; sequence", double(frame.sequence));
    }
    printFrame(frame, r, error_m, g_counted.last);
    noteFaults(frame, r);
  }

  void addStageTimes(const StageTimes& t) {
    stage_sum_us.prediction += double(t.prediction_us);
    stage_sum_us.measurement += double(t.measurement_us);
    stage_sum_us.search += double(t.search_us);
    stage_sum_us.validation += double(t.validation_us);
    stage_sum_us.update += double(t.update_us);
    stage_sum_us.detection += double(t.detection_us);
    stage_sum_us.promotion += double(t.promotion_us);
    stage_sum_us.total += double(t.total_us);
  }

  // The engine's answers to the injected faults, and the recovery after.
  void noteFaults(const Frame& frame, const FrameResult<S>& r) {
    if (frame.sequence == kShortTransferFrame) {
      s.short_transfer_seen = true;
      s.short_transfer_status = r.status;
    }
    if (frame.sequence == kBlackFrame) {
      s.black_seen = true;
      s.black_matched = r.status == Status::kOk ? r.matched - r.rejected : -1;
      s.black_state = r.state;
      logSink(LogLevel::kWarning, "black frame: matches accepted", double(s.black_matched));
    }
    if (s.black_seen && s.recovered_at < 0 && frame.sequence > kBlackFrame && r.status == Status::kOk &&
        r.matched - r.rejected > 0)
      s.recovered_at = frame.sequence;
  }
};

// The ground truth's path length over the run.
double pathLength() {
  double path_m = 0;
  Pose<double> prev, gt;
  static_cast<void>(g_dma.sensor().groundTruth(0, &prev));
  for (int i = 1; i < kFrames; ++i) {
    if (g_dma.sensor().groundTruth(i, &gt) != Status::kOk) continue;
    path_m += (gt.r_WC - prev.r_WC).norm();
    prev = gt;
  }
  return path_m;
}

struct Scores {
  double path_m = 0;
  double rms_m = 0;
};

Scores printScores(const RunStats& s) {
  Scores sc;
  sc.path_m = pathLength();
  sc.rms_m = s.processed > 0 ? std::sqrt(s.sum_err2 / s.processed) : 0.0;
  ConsoleLine()
      .text("frames ")
      .integer(s.processed)
      .text(" processed after the init frame, ")
      .integer(s.refused)
      .text(" refused, ")
      .integer(s.lost_or_reset)
      .text(" lost or reset")
      .print();
  ConsoleLine()
      .text("short transfer (frame ")
      .integer(kShortTransferFrame)
      .text("): ")
      .text(s.short_transfer_seen ? toString(s.short_transfer_status) : "not delivered")
      .text("; black frame (frame ")
      .integer(kBlackFrame)
      .text("): state ")
      .text(toString(s.black_state))
      .text(", accepted matches ")
      .integer(s.black_matched)
      .text("; tracking again at frame ")
      .integer(static_cast<long>(s.recovered_at))
      .print();
  ConsoleLine()
      .text("position error RMS ")
      .fixed(1e3 * sc.rms_m, 1)
      .text(" mm, max ")
      .fixed(1e3 * s.max_err, 1)
      .text(" mm, final ")
      .fixed(1e3 * s.final_err, 1)
      .text(" mm; path ")
      .fixed(sc.path_m, 3)
      .text(" m; bounds RMS ")
      .fixed(1e3 * kRmsFractionOfPath * sc.path_m, 1)
      .text(" mm, max ")
      .fixed(1e3 * kMaxFractionOfPath * sc.path_m, 1)
      .text(" mm")
      .print();
  return sc;
}

// The loop of a known instruction count, timed as the frames are; the ratio
// is 1 when the timer counts instructions (qemu -icount shift=0).
struct Calibration {
  std::uint64_t known = 0, measured = 0;
};

Calibration calibrate() {
  Calibration c;
  c.known = std::uint64_t(kCalibrationIterations) * kCalibrationLoopInstructions;
  c.measured = std::uint64_t(calibrationLoopTicks(kCalibrationIterations)) * kInstructionsPerTick;
  return c;
}

// The fixed-format lines examples/firmware/firmware_instructions.cmake reads
// (no ';' in them: the script's lines are CMake list items).
void printInstructions(const InstructionStats& tracked, std::uint64_t init_instructions, const StageSums& stages,
                       int stage_frames, const Calibration& c) {
  ConsoleLine()
      .text("instructions: processFrame mean ")
      .fixed(double(tracked.mean()), 0)
      .text(" worst ")
      .fixed(double(tracked.worst), 0)
      .text(" at frame ")
      .integer(static_cast<long>(tracked.worst_sequence))
      .text(" best ")
      .fixed(double(tracked.best), 0)
      .text(" over ")
      .integer(static_cast<long>(tracked.count))
      .text(" frames, init ")
      .fixed(double(init_instructions), 0)
      .print();
  // The engine's own stage split of the mean frame (us of emulated time x 1000).
  const double per_frame = stage_frames > 0 ? 1e3 / stage_frames : 0.0;
  ConsoleLine()
      .text("instructions: stages, mean per frame: prediction ")
      .fixed(stages.prediction * per_frame, 0)
      .text(" measurement ")
      .fixed(stages.measurement * per_frame, 0)
      .text(" search ")
      .fixed(stages.search * per_frame, 0)
      .text(" validation ")
      .fixed(stages.validation * per_frame, 0)
      .text(" update ")
      .fixed(stages.update * per_frame, 0)
      .text(" detection ")
      .fixed(stages.detection * per_frame, 0)
      .text(" promotion ")
      .fixed(stages.promotion * per_frame, 0)
      .text(" total ")
      .fixed(stages.total * per_frame, 0)
      .print();
  ConsoleLine()
      .text("instructions: calibration loop known ")
      .fixed(double(c.known), 0)
      .text(" measured ")
      .fixed(double(c.measured), 0)
      .text(" ratio ")
      .fixed(c.known > 0 ? double(c.measured) / double(c.known) : 0.0, 6)
      .print();
  ConsoleLine()
      .text("instructions: timer ticks x ")
      .integer(static_cast<long>(kInstructionsPerTick))
      .text(" (")
      .integer(static_cast<long>(kTimerClockHz / 1'000'000u))
      .text(" MHz timer: 1 ns per instruction under qemu -icount shift=0, otherwise wall time, not instructions)")
      .print();
}

struct Footprint {
  std::uint32_t ram_total = 0, flash_bytes = 0, stack_bytes = 0, stack_used = 0;
};

Footprint printFootprint() {
  Footprint fp;
  const std::uint32_t engine_bytes = sizeof g_engine;
  const std::uint32_t frame_bytes = sizeof g_frame_buffer;
  fp.stack_bytes = static_cast<std::uint32_t>(stackSizeBytes());
  fp.stack_used = static_cast<std::uint32_t>(stackHighWaterBytes());
  fp.ram_total = engine_bytes + frame_bytes + fp.stack_bytes;
  const std::uint32_t data_bytes = static_cast<std::uint32_t>(address(__data_end) - address(__data_start));
  const std::uint32_t bss_bytes = static_cast<std::uint32_t>(address(__bss_end__) - address(__bss_start__));
  // The image in flash: everything up to .data's load address, then .data.
  fp.flash_bytes = static_cast<std::uint32_t>(address(__data_load)) + data_bytes;
  ConsoleLine()
      .text("footprint: sizeof(Engine<ConfigF>) ")
      .integer(static_cast<long>(engine_bytes))
      .text(" B (Filter ")
      .integer(static_cast<long>(sizeof(Filter<Cfg>)))
      .text(" B), frame buffer ")
      .integer(static_cast<long>(frame_bytes))
      .text(" B, stack ")
      .integer(static_cast<long>(fp.stack_bytes))
      .text(" B reserved, high-water ")
      .integer(static_cast<long>(fp.stack_used))
      .text(" B; engine+frame+stack ")
      .integer(static_cast<long>(fp.ram_total))
      .text(" B of ")
      .integer(static_cast<long>(kRamBudgetBytes))
      .print();
  ConsoleLine()
      .text("image: flash ")
      .integer(static_cast<long>(fp.flash_bytes))
      .text(" B of ")
      .integer(static_cast<long>(kFlashBudgetBytes))
      .text(", .data ")
      .integer(static_cast<long>(data_bytes))
      .text(" B, .bss ")
      .integer(static_cast<long>(bss_bytes))
      .text(" B")
      .print();
  return fp;
}

// Every bound of the run (README.md); false when one was missed (printed).
bool checkBounds(const RunStats& s, const Scores& sc, const Footprint& fp) {
  if (s.processed < kMinProcessedFrames) fail("frames processed", s.processed, kMinProcessedFrames);
  if (!s.short_transfer_seen || s.short_transfer_status != Status::kBadData || s.refused != 1)
    fail("short transfer refused as bad data, the only refusal (refusals)", s.refused, 1);
  if (!s.black_seen || s.black_matched != 0 || s.black_state != TrackingState::kDegraded)
    fail("black frame reported degraded with no accepted match (accepted)", s.black_matched, 0);
  if (s.recovered_at < 0 || std::uint32_t(s.recovered_at) > kBlackFrame + kRecoveryFrames)
    fail("tracking again after the black frame (frame)", double(s.recovered_at), kBlackFrame + kRecoveryFrames);
  if (s.lost_or_reset != 0) fail("lost or reset frames", s.lost_or_reset, 0);
  if (!(sc.rms_m < kRmsFractionOfPath * sc.path_m))
    fail("position error RMS, m", sc.rms_m, kRmsFractionOfPath * sc.path_m);
  if (!(s.max_err < kMaxFractionOfPath * sc.path_m))
    fail("position error max, m", s.max_err, kMaxFractionOfPath * sc.path_m);
  if (fp.ram_total >= kRamBudgetBytes) fail("engine+frame+stack RAM, B", fp.ram_total, kRamBudgetBytes);
  if (fp.flash_bytes >= kFlashBudgetBytes) fail("flash image, B", fp.flash_bytes, kFlashBudgetBytes);
  if (fp.stack_used >= fp.stack_bytes) fail("stack high-water (stack exhausted), B", fp.stack_used, fp.stack_bytes);
  return !g_failed;
}

}  // namespace

int main() {
  tickTimerStart();
  printBanner();
  const Calibration calibration = calibrate();
  if (const Status st = startCamera(); st != Status::kOk) {
    ConsoleLine().text("didslam firmware: FAIL: camera setup: ").text(toString(st)).print();
    return static_cast<int>(ExitStatus::kSetupFailed);
  }
  DmaFedCamera camera;
  Scoring scoring;
  const FrameLoopOutcome end = runFrameLoop(camera, g_counted, scoring, 0);
  if (end.end == FrameLoopEnd::kNoFirstFrame || end.end == FrameLoopEnd::kInitFailed) {
    ConsoleLine().text("didslam firmware: FAIL: metric start: ").text(toString(end.status)).print();
    return static_cast<int>(ExitStatus::kSetupFailed);
  }
  if (end.end != FrameLoopEnd::kEndOfStream) {
    ConsoleLine().text("didslam firmware: FAIL: camera: ").text(toString(end.status)).print();
    return static_cast<int>(ExitStatus::kSetupFailed);
  }
  const Scores scores = printScores(scoring.s);
  printInstructions(g_counted.tracked, scoring.init_instructions, scoring.stage_sum_us, scoring.s.processed,
                    calibration);
  const Footprint footprint = printFootprint();
  if (!checkBounds(scoring.s, scores, footprint)) {
    ConsoleLine().text("didslam firmware: FAIL").print();
    return static_cast<int>(ExitStatus::kBoundMissed);
  }
  ConsoleLine().text("didslam firmware: PASS").print();
  return static_cast<int>(ExitStatus::kPass);
}
