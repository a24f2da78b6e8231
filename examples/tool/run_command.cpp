// `didslam run`: the engine (Algorithm 1) on the built-in synthetic
// sequence, a recorded dataset or a live V4L2 camera, writing the trajectory,
// per-frame rows, a summary and a plot into --out (run_outputs.hpp), and
// printing frames, time per frame, the r histogram (paper Table 1) and, with
// ground truth, ATE and RPE (SPEC §13).
#include <didslam/engine.hpp>
#include <didslam/inverse_depth.hpp>
#include <didslam/sim/engine_params.hpp>
#include <didslam/sim/synthetic_camera.hpp>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <thread>
#include <unistd.h>

#include "association_problem.hpp"
#include "commands.hpp"
#include "engine_config.hpp"
#include "option_values.hpp"
#include "run_outputs.hpp"
#include "run_plot.hpp"
#include "run_sources.hpp"
#include "trajectory_metrics.hpp"
#include "trajectory_svg.hpp"

using namespace didslam;
using namespace didslam::tool;

namespace {

using Cfg = ConfigF;
using S = Cfg::Scalar;

volatile std::sig_atomic_t g_interrupted = 0;
void onSignal(int) { g_interrupted = 1; }

std::int64_t steadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void runHelp(std::FILE* out) {
  std::fprintf(
      out,
      "usage: didslam run [--dataset DIR | --camera /dev/videoN] [--calib FILE] [--refs FILE]\n"
      "                   [--validator hohct|jcbb|ic|none] [--config FILE] [--max-frames N]\n"
      "                   [--fps F] [--out DIR] [--dump-problems FILE] [--quiet]\n"
      "       synthetic sequence only: [--trajectory rail|handheld] [--moving-object]\n"
      "                   [--moving-object-start S] [--repeated-pattern] [--flicker]\n"
      "                   [--noise GREY] [--seed N]\n"
      "       didslam run --help-config   (every --config key with its default)\n"
      "\n"
      "Without --dataset or --camera: the built-in synthetic sequence (424x240 at 15 fps,\n"
      "a textured room along a rail, started from a marker's four corners).\n"
      "  --dataset DIR   TUM (rgb.txt), EuRoC (mav0/cam0) or a folder of numbered frames\n"
      "  --camera DEV    a live V4L2 camera (needs --calib and --refs)\n"
      "  --calib FILE    'width height fx fy cx cy k1 k2 p1 p2 k3' (else the dataset's)\n"
      "  --refs FILE     reference points 'X Y Z u v' in the first frame (SPEC §9; else\n"
      "                  DIR/reference_points.txt)\n"
      "  --config FILE   engine parameters as 'key = value' lines\n"
      "  --fps F         frame rate: times of a plain folder without time stamps; the\n"
      "                  rate asked of a camera\n"
      "  --out DIR       where trajectory.tum, frames.csv, summary.txt, trajectory.svg\n"
      "                  go (default ./didslam-out)\n"
      "  --dump-problems FILE  each frame's association problem (didslam validate format)\n"
      "  --moving-object-start S  the moving panel waits S seconds, then sweeps (implies\n"
      "                  --moving-object)\n"
      "  --noise GREY    sensor noise of the synthetic camera, grey levels (default 0;\n"
      "                  the engine tests use 2)\n"
      "Ctrl-C stops cleanly: the files hold every frame done.\n");
}

struct RunOptions {
  std::string dataset, camera, calib, refs, config, out = "didslam-out", dump_problems;
  const char* validator = nullptr;
  long max_frames = -1;
  double fps = 0;
  bool quiet = false;
  bool help_config = false;
  sim::SyntheticCameraConfig synthetic;
  bool synthetic_switch = false;  // a synthetic-only option was given
};

// 0: parsed; 1: --help done; 2: bad usage (reason printed).
int parseRunOptions(int argc, char** argv, RunOptions* o) {
  o->synthetic.frame_count = 300;
  auto bad = [](const std::string& why) {
    std::fprintf(stderr, "didslam run: %s (try --help)\n", why.c_str());
    return 2;
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char* value = i + 1 < argc ? argv[i + 1] : nullptr;
    auto takeString = [&](std::string* dst) {
      if (!value) return false;
      *dst = value;
      ++i;
      return true;
    };
    long v = 0;
    if (a == "--help" || a == "-h") {
      runHelp(stdout);
      return 1;
    } else if (a == "--help-config") {
      o->help_config = true;
    } else if (a == "--dataset" || a == "--camera" || a == "--calib" || a == "--refs" ||
               a == "--config" || a == "--out" || a == "--dump-problems") {
      std::string* dst = a == "--dataset" ? &o->dataset
                         : a == "--camera" ? &o->camera
                         : a == "--calib"  ? &o->calib
                         : a == "--refs"   ? &o->refs
                         : a == "--config" ? &o->config
                         : a == "--out"    ? &o->out
                                           : &o->dump_problems;
      if (!takeString(dst) || dst->empty()) return bad(a + " needs a path");
    } else if (a == "--validator") {
      if (!value) return bad("--validator needs hohct, jcbb, ic or none");
      o->validator = argv[++i];
    } else if (a == "--max-frames") {
      if (!value || !parseWholeNumber(argv[++i], 2, 100000000L, &o->max_frames))
        return bad("--max-frames takes a whole number from 2 to 100000000");
      o->synthetic.frame_count = int(std::min(o->max_frames, 1000000L));
    } else if (a == "--fps") {
      if (!value || !parseRealNumber(argv[++i], 0.1, 1000.0, &o->fps))
        return bad("--fps takes a number from 0.1 to 1000");
    } else if (a == "--trajectory") {
      const std::string t = value ? argv[++i] : "";
      if (t == "rail") o->synthetic.trajectory = sim::TrajectoryKind::kRail;
      else if (t == "handheld") o->synthetic.trajectory = sim::TrajectoryKind::kHandHeld;
      else return bad("--trajectory takes rail or handheld");
      o->synthetic_switch = true;
    } else if (a == "--seed") {
      if (!value || !parseWholeNumber(argv[++i], 0, 2147483647L, &v))
        return bad("--seed takes a whole number from 0 to 2147483647");
      o->synthetic.seed = std::uint64_t(v);
      o->synthetic_switch = true;
    } else if (a == "--moving-object") {
      o->synthetic.switches.moving_object = o->synthetic_switch = true;
    } else if (a == "--moving-object-start") {
      double start_s = 0;
      if (!value || !parseRealNumber(argv[++i], 0.0, 1e6, &start_s))
        return bad("--moving-object-start takes seconds from 0 to 1000000");
      o->synthetic.switches.moving_object = o->synthetic_switch = true;
      o->synthetic.switches.moving_object_start_s = start_s;
    } else if (a == "--noise") {
      if (!value || !parseRealNumber(argv[++i], 0.0, 100.0, &o->synthetic.noise_sigma))
        return bad("--noise takes grey levels from 0 to 100");
      o->synthetic_switch = true;
    } else if (a == "--repeated-pattern") {
      o->synthetic.switches.repeated_pattern = o->synthetic_switch = true;
    } else if (a == "--flicker") {
      o->synthetic.switches.specular_flicker = o->synthetic_switch = true;
    } else if (a == "--quiet") {
      o->quiet = true;
    } else {
      return bad("unknown option '" + a + "'");
    }
  }
  if (!o->dataset.empty() && !o->camera.empty()) return bad("--dataset and --camera exclude each other");
  if ((!o->dataset.empty() || !o->camera.empty()) && o->synthetic_switch)
    return bad("--trajectory, --seed, --noise, --moving-object(-start), --repeated-pattern and --flicker are for the synthetic sequence");
  if (o->dataset.empty() && o->camera.empty() && (!o->calib.empty() || !o->refs.empty()))
    return bad("--calib and --refs need --dataset or --camera");
  return 0;
}

// Defaults, then the source's own defaults, then --config, then --validator.
bool buildParams(const RunOptions& o, EngineParams<S>* params, std::string* error) {
  // The synthetic camera's own parameters (sim/engine_params.hpp).
  if (o.dataset.empty() && o.camera.empty()) *params = sim::syntheticEngineParams<S>();
  if (!o.config.empty() && !readEngineConfig(o.config, params, error)) return false;
  if (o.validator) {
    const std::string m = o.validator;
    if (m == "hohct") params->validator = ValidationMethod::kHohct;
    else if (m == "jcbb") params->validator = ValidationMethod::kJcbb;
    else if (m == "ic") params->validator = ValidationMethod::kIndividual;
    else if (m == "none") params->validator = ValidationMethod::kNone;
    else {
      *error = "--validator takes hohct, jcbb, ic or none, not '" + m + "'";
      return false;
    }
  }
  params->clock_ns = steadyNs;
  return true;
}


// --dump-problems: each frame's association problem in the validate format.
struct ProblemDump {
  std::FILE* file = nullptr;
  long written = 0;
  std::vector<double> g, S_joint;
  static void sink(void* context, const AssociationProblemView<S>& p) {
    auto* self = static_cast<ProblemDump*>(context);
    const int rows = 2 * p.m;
    self->g.assign(p.g, p.g + rows);
    self->S_joint.resize(std::size_t(rows) * rows);
    for (int c = 0; c < rows; ++c)
      for (int r = 0; r < rows; ++r) self->S_joint[std::size_t(c) * rows + r] = p.S_joint(r, c);
    std::fprintf(self->file, "# frame %u\n%s", unsigned(p.frame_index),
                 formatAssociationProblem(p.m, self->g.data(), self->S_joint.data()).c_str());
    std::fflush(self->file);
    ++self->written;
  }
};

// What the run accumulates for the report.
struct RunTally {
  long acquired = 0, processed = 0, refused = 0, skipped = 0, timeouts = 0, reopened = 0;
  long r_hist[4] = {0, 0, 0, 0};
  long matched = 0, features = 0;
  double sum_t = 0, sum_t2 = 0, max_t = 0;
  std::vector<StampedPose> estimate;
  std::map<std::uint32_t, Eigen::Vector3d> map_points;  // last estimate per feature id
  bool interrupted = false;
  std::string stop_reason;  // non-empty: the source failed
};

void recordMapPoints(const Engine<Cfg>& engine, RunTally* tally) {
  const Filter<Cfg>& f = engine.filter();
  for (int i = 0; i < f.featureCount(); ++i) {
    Vec3<S> p;
    if (inverseDepthToEuclidean<S>(f.feature(i), p, nullptr) == Status::kOk)
      tally->map_points[engine.featureId(i)] = p.cast<double>();
  }
}

void showProgress(long done, long total, double mean_us) {
  const int width = 30;
  const int filled = total > 0 ? int(width * std::min(1.0, double(done) / double(total))) : 0;
  char bar[width + 1];
  for (int i = 0; i < width; ++i) bar[i] = i < filled ? '#' : '.';
  bar[width] = '\0';
  if (total > 0)
    std::fprintf(stderr, "\r[%s] %ld/%ld frames  %.2f ms/frame ", bar, done, total, mean_us * 1e-3);
  else
    std::fprintf(stderr, "\r%ld frames  %.2f ms/frame ", done, mean_us * 1e-3);
  std::fflush(stderr);
}

// One acquire with the live camera's recovery policy (STYLE 3: the port is
// mechanism, this is the application's policy). kOk: *frame is held.
Status acquireFrame(RunSource& src, Frame* frame, RunTally* tally) {
  const int kTimeoutMs = 1000;
  const int kMaxTimeouts = 10;     // a camera silent for 10 s is given up
  const int kMaxReopenTries = 30;  // one a second
  int timeouts = 0;
  for (;;) {
    if (g_interrupted) return Status::kEndOfStream;
    const Status st = src.port->acquire(kTimeoutMs, frame);
    if (st == Status::kTimeout && src.live && ++timeouts < kMaxTimeouts) {
      ++tally->timeouts;
      continue;
    }
    if (st == Status::kDeviceLost && src.reopen) {
      std::fprintf(stderr, "\ndidslam run: camera lost (%s); waiting for it to come back\n",
                   src.last_error ? src.last_error().c_str() : "");
      for (int k = 0; k < kMaxReopenTries && !g_interrupted; ++k) {
        std::this_thread::sleep_for(std::chrono::seconds(1));
        if (src.reopen() == Status::kOk) {
          ++tally->reopened;
          std::fprintf(stderr, "didslam run: camera back\n");
          break;
        }
      }
      if (tally->reopened > 0 && !g_interrupted) continue;
    }
    return st;
  }
}

std::string percent(long n, long of) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f %%", of > 0 ? 100.0 * double(n) / double(of) : 0.0);
  return b;
}

std::string summarise(const RunOptions& o, const RunSource& src, const EngineParams<S>& params,
                      const RunTally& t, const TrajectoryErrors* errors,
                      const std::string& eval_error) {
  std::string s;
  char line[512];
  auto add = [&](const char* fmt, auto... args) {
    std::snprintf(line, sizeof line, fmt, args...);
    s += line;
  };
  add("source      %s\n", src.description.c_str());
  add("validator   %s\n", toString(params.validator));
  if (!o.config.empty()) add("config      %s\n", o.config.c_str());
  add("frames      %ld acquired, %ld processed, %ld refused by the engine, %ld bad frames skipped%s\n",
      t.acquired, t.processed, t.refused, t.skipped, t.interrupted ? " (interrupted)" : "");
  if (t.timeouts || t.reopened) add("camera      %ld timeouts, %ld reopenings\n", t.timeouts, t.reopened);
  if (!t.stop_reason.empty()) add("stopped     %s\n", t.stop_reason.c_str());
  if (t.processed > 0) {
    const double mean = t.sum_t / double(t.processed);
    const double sd = std::sqrt(std::fmax(0.0, t.sum_t2 / double(t.processed) - mean * mean));
    add("time        %.3f +- %.3f ms per frame (max %.3f ms)\n", mean * 1e-3, sd * 1e-3, t.max_t * 1e-3);
    add("per frame   %.1f matches, %.1f features\n", double(t.matched) / double(t.processed),
        double(t.features) / double(t.processed));
  }
  const long with_m = t.r_hist[0] + t.r_hist[1] + t.r_hist[2] + t.r_hist[3];
  add("r histogram over %ld frames with matches: r=0 %s, r=1 %s, r=2 %s, r>=3 %s\n", with_m,
      percent(t.r_hist[0], with_m).c_str(), percent(t.r_hist[1], with_m).c_str(),
      percent(t.r_hist[2], with_m).c_str(), percent(t.r_hist[3], with_m).c_str());
  add("map points  %zu features over the run\n", t.map_points.size());
  if (errors) {
    const TrajectoryErrors& e = *errors;
    const double pct = e.path_length_m > 0 ? 100.0 / e.path_length_m : 0.0;
    add("ground truth %d poses associated, path %.3f m\n", e.associated, e.path_length_m);
    add("ATE raw     %.4f m (%.2f %% of path; metric start alone, no alignment)\n",
        e.ate_raw_rmse_m, e.ate_raw_rmse_m * pct);
    add("ATE SE(3)   %.4f m RMSE (%.2f %% of path), max %.4f m\n", e.ate_se3_rmse_m,
        e.ate_se3_rmse_m * pct, e.ate_se3_max_m);
    add("ATE Sim(3)  %.4f m RMSE, scale %.4f (scale error %+.2f %%)\n", e.ate_sim3_rmse_m,
        e.sim3_scale, 100.0 * (e.sim3_scale - 1.0));
    add("RPE %.1f s   %d pairs, %.4f m RMSE, %.3f deg RMSE\n", e.rpe_delta_s, e.rpe_pairs,
        e.rpe_trans_rmse_m, e.rpe_rot_rmse_deg);
  } else if (!eval_error.empty()) {
    add("ground truth not evaluated: %s\n", eval_error.c_str());
  }
  return s;
}

}  // namespace

int runCommand(int argc, char** argv) {
  RunOptions o;
  if (const int st = parseRunOptions(argc, argv, &o); st != 0) return st == 1 ? 0 : 2;
  std::string error;
  EngineParams<S> params;
  if (!buildParams(o, &params, &error)) {
    std::fprintf(stderr, "didslam run: %s\n", error.c_str());
    return 2;
  }
  if (o.help_config) {
    writeEngineConfig(stdout, params);
    return 0;
  }

  RunSource src;
  bool opened = false;
  if (!o.dataset.empty()) {
    opened = openDatasetSource(o.dataset, o.calib, o.refs, o.fps > 0 ? o.fps : 30.0, &src, &error);
  } else if (!o.camera.empty()) {
    CameraRequest req;
    req.fps = o.fps;
    opened = openCameraSource(o.camera, o.calib, o.refs, req, &src, &error);
  } else {
    opened = openSyntheticSource(o.synthetic, &src, &error);
    if (opened) {
      const sim::SyntheticCameraConfig& c = o.synthetic;
      src.description = std::string("built-in synthetic sequence, ") +
                        (c.trajectory == sim::TrajectoryKind::kRail ? "rail" : "hand-held") +
                        ", " + std::to_string(c.width) + "x" + std::to_string(c.height) + ", " +
                        std::to_string(c.frame_count) + " frames" +
                        (c.switches.moving_object ? ", moving object" : "") +
                        (c.switches.repeated_pattern ? ", repeated pattern" : "") +
                        (c.switches.specular_flicker ? ", flicker" : "");
    }
  }
  if (!opened) {
    std::fprintf(stderr, "didslam run: %s\n", error.c_str());
    return 1;
  }

  RunOutputs out;
  if (!out.open(o.out, &error)) {
    std::fprintf(stderr, "didslam run: %s\n", error.c_str());
    return 1;
  }
  if (o.dataset.empty() && o.camera.empty() &&
      !out.writeTum("groundtruth.tum", src.ground_truth, &error)) {
    std::fprintf(stderr, "didslam run: %s\n", error.c_str());
    return 1;
  }
  ProblemDump dump;
  if (!o.dump_problems.empty()) {
    dump.file = std::fopen(o.dump_problems.c_str(), "w");
    if (!dump.file) {
      std::fprintf(stderr, "didslam run: %s: cannot write: %s\n", o.dump_problems.c_str(),
                   std::strerror(errno));
      return 1;
    }
  }

  std::vector<ReferencePoint<S>> refs;
  for (const ReferencePoint<double>& r : src.references) {
    ReferencePoint<S> p;
    p.X_W = r.X_W.cast<S>();
    p.uv = r.uv.cast<S>();
    refs.push_back(p);
  }
  static Engine<Cfg> engine;  // about a megabyte: not on the stack
  RunTally tally;
  g_interrupted = 0;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  const bool progress = !o.quiet && isatty(STDERR_FILENO);
  const long total = o.max_frames > 0 && src.total_frames > 0
                         ? std::min<long>(o.max_frames, src.total_frames)
                         : (o.max_frames > 0 ? o.max_frames : src.total_frames);
  std::printf("didslam run: %s; validator %s; output %s/\n", src.description.c_str(),
              toString(params.validator), out.dir().c_str());

  // The metric start (Algorithm 2) on the first good frame.
  Frame frame;
  Status st = Status::kOk;
  for (;;) {
    st = acquireFrame(src, &frame, &tally);
    if (st != Status::kBadData) break;
    ++tally.acquired;
    ++tally.skipped;
    std::fprintf(stderr, "didslam run: bad frame skipped: %s\n", src.last_error().c_str());
  }
  if (st != Status::kOk) {
    std::fprintf(stderr, "didslam run: no first frame: %s%s%s\n", toString(st),
                 src.last_error().empty() ? "" : ": ", src.last_error().c_str());
    return 1;
  }
  ++tally.acquired;
  st = engine.init(castIntrinsics<S>(src.calibration), params, frame, refs.data(), int(refs.size()));
  const double t0 = double(frame.timestamp_ns) * 1e-9;
  static_cast<void>(src.port->release());
  if (st != Status::kOk) {
    std::fprintf(stderr, "didslam run: metric start failed on the first frame: %s "
                         "(check --refs and --calib)\n", toString(st));
    return 1;
  }
  if (dump.file) engine.setProblemSink(&ProblemDump::sink, &dump);
  tally.estimate.push_back(stampedPose<S>(t0, engine.filter().pose().r_WC,
                                               engine.filter().pose().q_WC));
  out.writePose(tally.estimate.back());
  FrameRow init_row;
  init_row.t = t0;
  init_row.status = toString(Status::kOk);
  init_row.state = "init";
  init_row.features = engine.filter().featureCount();
  init_row.candidates = engine.candidateCount();
  out.writeFrame(init_row);
  recordMapPoints(engine, &tally);

  while (!g_interrupted && (o.max_frames < 0 || tally.acquired < o.max_frames)) {
    st = acquireFrame(src, &frame, &tally);
    if (st == Status::kEndOfStream) break;
    FrameRow row;
    row.index = tally.acquired++;
    if (st != Status::kOk) {
      row.status = toString(st);
      out.writeFrame(row);
      if (st == Status::kBadData) {  // a corrupt file: skipped and counted
        ++tally.skipped;
        if (!o.quiet) std::fprintf(stderr, "\ndidslam run: bad frame skipped: %s\n", src.last_error().c_str());
        continue;
      }
      tally.stop_reason = std::string("source: ") + toString(st) +
                          (src.last_error().empty() ? "" : ": " + src.last_error());
      break;
    }
    const FrameResult<S> r = engine.processFrame(frame);
    static_cast<void>(src.port->release());
    row.t = double(frame.timestamp_ns) * 1e-9;
    row.status = toString(r.status);
    if (r.status != Status::kOk) {  // refused (wrong size, time backwards): engine unchanged
      ++tally.refused;
      out.writeFrame(row);
      continue;
    }
    row.state = toString(r.state);
    row.predicted = r.predicted;
    row.searched = r.searched;
    row.matched = r.matched;
    row.rejected = r.rejected;
    row.features = r.features;
    row.candidates = r.candidates;
    row.initialised = r.initialised;
    row.removed = r.removed;
    row.evaluated = r.validator_evaluated;
    row.times = r.times;
    out.writeFrame(row);
    const StampedPose p = stampedPose<S>(row.t, r.pose.r_WC, r.pose.q_WC);
    tally.estimate.push_back(p);
    out.writePose(p);
    recordMapPoints(engine, &tally);

    ++tally.processed;
    tally.sum_t += r.times.total_us;
    tally.sum_t2 += r.times.total_us * r.times.total_us;
    tally.max_t = std::max(tally.max_t, r.times.total_us);
    tally.matched += r.matched;
    tally.features += r.features;
    if (r.matched > 0) ++tally.r_hist[r.rejected < 3 ? r.rejected : 3];
    if (progress) {
      if (tally.acquired % 5 == 0) showProgress(tally.acquired, total, tally.sum_t / double(tally.processed));
    } else if (!o.quiet && row.index % 50 == 0) {
      std::printf("frame %5ld  %-8s features %2d candidates %2d matched %2d rejected %d  %7.0f us\n",
                  row.index, toString(r.state), r.features, r.candidates, r.matched, r.rejected,
                  r.times.total_us);
    }
  }
  tally.interrupted = g_interrupted != 0;
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (progress) std::fprintf(stderr, "\n");
  if (dump.file) std::fclose(dump.file);

  bool files_ok = out.close(&error);
  if (!files_ok) std::fprintf(stderr, "didslam run: %s\n", error.c_str());

  TrajectoryErrors errors;
  std::string eval_error;
  bool evaluated = false;
  if (!src.ground_truth.empty())
    evaluated = evaluateTrajectory(src.ground_truth, tally.estimate, 0.02, 1.0, &errors, &eval_error);
  std::string summary = summarise(o, src, params, tally, evaluated ? &errors : nullptr, eval_error);
  std::fputs(summary.c_str(), stdout);
  if (!out.writeText("summary.txt", summary, &error)) {
    std::fprintf(stderr, "didslam run: %s\n", error.c_str());
    files_ok = false;
  }
  TrajectoryPlot plot;
  plot.title = src.description + ", " + toString(params.validator);
  for (const StampedPose& p : tally.estimate) plot.estimate.push_back(p.r_WC);
  for (const StampedPose& p : src.ground_truth) plot.ground_truth.push_back(p.r_WC);
  for (const auto& kv : tally.map_points) plot.map_points.push_back(kv.second);
  if (!writeTrajectorySvg(out.path("trajectory.svg"), plot, &error)) {
    std::fprintf(stderr, "didslam run: %s\n", error.c_str());
    files_ok = false;
  }
  if (!plotRunFolder(out.dir(), src.ground_truth, &error)) {  // run.png
    std::fprintf(stderr, "didslam run: %s\n", error.c_str());
    files_ok = false;
  }
  if (!tally.stop_reason.empty()) {
    std::fprintf(stderr, "didslam run: stopped: %s\n", tally.stop_reason.c_str());
    return 1;
  }
  if (tally.processed == 0) {
    std::fprintf(stderr, "didslam run: no frame was processed after the first\n");
    return 1;
  }
  return files_ok ? 0 : 1;
}
