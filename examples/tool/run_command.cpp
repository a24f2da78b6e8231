// `didslam run`: the engine (Algorithm 1) on the built-in synthetic
// sequence, a recorded dataset or a live V4L2 camera, writing the trajectory,
// per-frame rows, a summary and a plot into --out (run_outputs.hpp), and
// printing frames, time per frame, the r histogram (paper Table 1) and, with
// ground truth, ATE and RPE (SPEC §13).
#include <didslam/engine.hpp>
#include <didslam/frame_loop.hpp>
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
#include "marker_start.hpp"
#include "option_parser.hpp"
#include "option_values.hpp"
#include "run_outputs.hpp"
#include "run_plot.hpp"
#include "run_scenarios.hpp"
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
      "usage: didslam run [--dataset DIR | --camera /dev/videoN] [--calib FILE]\n"
      "                   [--refs FILE | --marker SIZE_M [--marker-at X,Y,Z] | --board XxY:SQUARE_M]\n"
      "                   [--readout-s S]\n"
      "                   [--validator hohct|jcbb|onepoint|ic|none] [--config FILE] [--max-frames N]\n"
      "                   [--fps F] [--out DIR] [--dump-problems FILE] [--quiet]\n"
      "       synthetic sequence only: [--trajectory rail|handheld|sweep] [--moving-object]\n"
      "                   [--moving-object-start S] [--repeated-pattern] [--flicker]\n"
      "                   [--noise GREY] [--seed N]\n"
      "       any source: [--cover START:FRAMES] [--freeze START:FRAMES] [--blank START:FRAMES]\n"
      "                   [--shake FRAME:DEGREES[:FRAMES]]\n"
      "       didslam run --help-config   (every --config key with its default)\n"
      "\n"
      "Without --dataset or --camera: the built-in synthetic sequence (424x240 at 15 fps,\n"
      "a textured room along a rail, started from a marker's four corners).\n"
      "  --dataset DIR   TUM (rgb.txt), EuRoC (mav0/cam0) or a folder of numbered frames\n"
      "  --camera DEV    a live V4L2 camera (needs --calib, and --refs or --marker)\n"
      "  --calib FILE    'width height fx fy cx cy k1 k2 p1 p2 k3 [readout_s]' (else the\n"
      "                  dataset's)\n"
      "  --readout-s S   the camera's rolling-shutter readout, seconds from the first row\n"
      "                  to the last (0: global shutter; else the calibration's)\n"
      "  --refs FILE     reference points 'X Y Z u v' in the first frame (SPEC §9; else\n"
      "                  DIR/reference_points.txt)\n"
      "  --marker SIZE_M start when the square marker (docs/marker.svg) is seen, its\n"
      "                  black square SIZE_M metres wide, and start again from it when\n"
      "                  lost; W is the marker's frame (centre at the origin, x right, y\n"
      "                  down as its code reads, z into it), on the synthetic sequence\n"
      "                  the room's (its marker is 0.5 m)\n"
      "  --marker-at X,Y,Z  the marker's centre in W, metres (its axes stay W's)\n"
      "  --board XxY:SQUARE_M  as --marker, from a whole checkerboard of X by Y squares\n"
      "                  of SQUARE_M (one of X, Y even, the other odd): W is the board's,\n"
      "                  origin at the inner corner by its top-left black square (X squares\n"
      "                  along the top), x along the X squares, y down, z into it\n"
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
      "Ctrl-C stops cleanly: the files hold every frame done.\n\n");
  scenarioHelp(out);
}

struct RunOptions {
  std::string dataset, camera, calib, refs, config, out = "didslam-out", dump_problems;
  const char* validator = nullptr;
  long max_frames = -1;
  double fps = 0;
  double readout_s = -1;  // < 0: the calibration's
  double marker_m = 0;    // > 0: --marker, the black square's side
  int board_x = 0, board_y = 0;  // --board: squares
  double board_m = 0;            // > 0: --board, a square's side
  bool startsFromMarker() const { return marker_m > 0 || board_m > 0; }
  bool marker_at_given = false;
  Vec3<double> marker_at = Vec3<double>::Zero();  // --marker-at
  bool quiet = false;
  bool help_config = false;
  sim::SyntheticCameraConfig synthetic;
  bool synthetic_switch = false;  // a synthetic-only option was given
  RunScenarios scenarios;         // --cover, --freeze, --blank, --shake
};

// The options of the source, the output files and the frame budget.
void addSourceOptions(OptionParser& p, RunOptions* o) {
  const auto path = [](std::string* dst) {
    return [dst](const char* v) {
      *dst = v;
      return !dst->empty();
    };
  };
  p.value("--dataset", "--dataset needs a path", path(&o->dataset));
  p.value("--camera", "--camera needs a path", path(&o->camera));
  p.value("--calib", "--calib needs a path", path(&o->calib));
  p.value("--refs", "--refs needs a path", path(&o->refs));
  p.value("--marker", "--marker takes the marker's side in metres, from 0.01 to 100",
          [o](const char* v) { return parseRealNumber(v, 0.01, 100.0, &o->marker_m); });
  p.value("--board",
          "--board takes XxY:SQUARE_M, X and Y squares from 3 to 16 (one even, one odd: the corner "
          "squares must differ in colour), the side from 0.001 to 10 m",
          [o](const char* v) {
            std::string f[2], xy[2];
            long x = 0, y = 0;
            if (splitFields(v, ':', f, 2) != 2 || splitFields(f[0].c_str(), 'x', xy, 2) != 2 ||
                !parseWholeNumber(xy[0].c_str(), 3, 16, &x) || !parseWholeNumber(xy[1].c_str(), 3, 16, &y) ||
                (x + y) % 2 == 0 || !parseRealNumber(f[1].c_str(), 0.001, 10.0, &o->board_m))
              return false;
            o->board_x = int(x);
            o->board_y = int(y);
            return true;
          });
  p.value("--marker-at", "--marker-at takes X,Y,Z in metres, each within 1e6", [o](const char* v) {
    std::string f[3];
    if (splitFields(v, ',', f, 3) != 3) return false;
    for (int i = 0; i < 3; ++i)
      if (!parseRealNumber(f[i].c_str(), -1e6, 1e6, &o->marker_at(i))) return false;
    return o->marker_at_given = true;
  });
  p.value("--config", "--config needs a path", path(&o->config));
  p.value("--out", "--out needs a path", path(&o->out));
  p.value("--dump-problems", "--dump-problems needs a path", path(&o->dump_problems));
  p.value("--validator", "--validator needs hohct, jcbb, ic or none", [o](const char* v) {
    o->validator = v;  // checked with the engine parameters (buildParams)
    return true;
  });
  p.value("--max-frames", "--max-frames takes a whole number from 2 to 100000000", [o](const char* v) {
    if (!parseWholeNumber(v, 2, 100000000L, &o->max_frames)) return false;
    o->synthetic.frame_count = int(std::min(o->max_frames, 1000000L));
    return true;
  });
  p.value("--readout-s", "--readout-s takes seconds from 0 to 1",
          [o](const char* v) { return parseRealNumber(v, 0.0, 1.0, &o->readout_s); });
  p.value("--fps", "--fps takes a number from 0.1 to 1000",
          [o](const char* v) { return parseRealNumber(v, 0.1, 1000.0, &o->fps); });
  p.flag("--quiet", [o] { o->quiet = true; });
  p.flag("--help-config", [o] { o->help_config = true; });
}

// The options of the built-in synthetic sequence only.
void addSyntheticOptions(OptionParser& p, RunOptions* o) {
  sim::SyntheticCameraConfig& c = o->synthetic;
  bool& given = o->synthetic_switch;
  p.value("--trajectory", "--trajectory takes rail, handheld or sweep", [&c, &given](const char* v) {
    given = true;
    if (std::strcmp(v, "rail") == 0) c.trajectory = sim::TrajectoryKind::kRail;
    else if (std::strcmp(v, "handheld") == 0) c.trajectory = sim::TrajectoryKind::kHandHeld;
    else if (std::strcmp(v, "sweep") == 0) c.trajectory = sim::TrajectoryKind::kSweep;
    else return false;
    return true;
  });
  p.value("--seed", "--seed takes a whole number from 0 to 2147483647", [&c, &given](const char* v) {
    long seed = 0;
    if (!parseWholeNumber(v, 0, 2147483647L, &seed)) return false;
    c.seed = std::uint64_t(seed);
    return given = true;
  });
  p.flag("--moving-object", [&c, &given] { c.switches.moving_object = given = true; });
  p.value("--moving-object-start", "--moving-object-start takes seconds from 0 to 1000000",
          [&c, &given](const char* v) {
            double start_s = 0;
            if (!parseRealNumber(v, 0.0, 1e6, &start_s)) return false;
            c.switches.moving_object = given = true;
            c.switches.moving_object_start_s = start_s;
            return true;
          });
  p.value("--noise", "--noise takes grey levels from 0 to 100", [&c, &given](const char* v) {
    return given = parseRealNumber(v, 0.0, 100.0, &c.noise_sigma);
  });
  p.flag("--repeated-pattern", [&c, &given] { c.switches.repeated_pattern = given = true; });
  p.flag("--flicker", [&c, &given] { c.switches.specular_flicker = given = true; });
}

OptionParser::Parsed parseRunOptions(int argc, char** argv, RunOptions* o) {
  o->synthetic.frame_count = 300;
  OptionParser p("didslam run", "try --help", runHelp);
  addSourceOptions(p, o);
  addSyntheticOptions(p, o);
  bool shake = false;
  addScenarioOptions(p, &o->scenarios, &shake);
  const OptionParser::Parsed parsed = p.parse(argc, argv);
  if (parsed != OptionParser::Parsed::kOk) return parsed;
  const bool real = !o->dataset.empty() || !o->camera.empty();
  if (real && shake) shakeAsWarp(&o->scenarios);  // the trajectory of a dataset is what it is
  o->synthetic.shake = o->scenarios.shake;
  const char* conflict = nullptr;
  if (!o->scenarios.error.empty()) conflict = o->scenarios.error.c_str();
  else if (!o->dataset.empty() && !o->camera.empty()) conflict = "--dataset and --camera exclude each other";
  else if (real && o->synthetic_switch)
    conflict = "--trajectory, --seed, --noise, --moving-object(-start), --repeated-pattern and --flicker are for the synthetic sequence";
  else if (!o->refs.empty() && o->startsFromMarker()) conflict = "--refs, --marker and --board exclude each other";
  else if (o->marker_m > 0 && o->board_m > 0) conflict = "--refs, --marker and --board exclude each other";
  else if (o->marker_at_given && o->marker_m <= 0) conflict = "--marker-at needs --marker";
  else if (!real && (!o->calib.empty() || !o->refs.empty() || o->readout_s >= 0))
    conflict = "--calib, --refs and --readout-s need --dataset or --camera";
  if (conflict == nullptr) return parsed;
  p.usageError(conflict);
  return OptionParser::Parsed::kBad;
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
    else if (m == "onepoint") params->validator = ValidationMethod::kOnePointRansac;
    else if (m == "ic") params->validator = ValidationMethod::kIndividual;
    else if (m == "none") params->validator = ValidationMethod::kNone;
    else {
      *error = "--validator takes hohct, jcbb, onepoint, ic or none, not '" + m + "'";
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
  std::vector<StampedPose> estimate;  ///< the poses that are measurements (not lost)
  long lost = 0;                       ///< frames lost (their poses left out)
  /// Each loss and relocalisation: the frame, its time, and for a
  /// relocalisation the inliers of its pose (SPEC §8a).
  struct Event {
    long frame;
    double t;
    TrackingState state;
    int inliers;
  };
  std::vector<Event> events;
  /// The last estimate of each feature, by (start, id): a --marker restart
  /// is a new map whose ids count from 0 again.
  std::map<std::uint64_t, Eigen::Vector3d> map_points;
  bool interrupted = false;
  std::string stop_reason;  // non-empty: the source failed
  long marker_wait = 0;      ///< --marker: frames looked at before the start
  long marker_restarts = 0;  ///< --marker: lost engines started again from it
};

void recordMapPoints(const Engine<Cfg>& engine, RunTally* tally) {
  const Filter<Cfg>& f = engine.filter();
  for (int i = 0; i < f.featureCount(); ++i) {
    Vec3<S> p;
    if (engine.isPoseClone(i)) continue;
    if (inverseDepthToEuclidean<S>(f.feature(i), p, nullptr) == Status::kOk)
      tally->map_points[(std::uint64_t(tally->marker_restarts) << 32) | engine.featureId(i)] = p.cast<double>();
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

// The source as runFrameLoop sees it: the port with the live camera's
// recovery policy around acquire (STYLE 3: the port is mechanism, this is the
// application's policy). Ctrl-C ends the stream.
struct PolicySource {
  RunSource& src;
  RunTally* tally;
  FrameDisturbance* disturbance;  // --cover, --freeze, --blank

  Status acquire(int timeout_ms, Frame* frame) {
    const Status st = acquireFromPort(timeout_ms, frame);
    disturbance->apply(st, frame);
    return st;
  }

  Status acquireFromPort(int timeout_ms, Frame* frame) {
    const int kMaxTimeouts = 10;  // a camera silent for 10 s is given up
    int timeouts = 0;
    for (;;) {
      if (g_interrupted) return Status::kEndOfStream;
      const Status st = src.port->acquire(timeout_ms, frame);
      if (st == Status::kTimeout && src.live && ++timeouts < kMaxTimeouts) {
        ++tally->timeouts;
        continue;
      }
      if (st == Status::kDeviceLost && src.reopen && reopen()) continue;
      return st;
    }
  }
  Status release() { return src.port->release(); }

  // True to acquire again: the camera came back (now or before).
  bool reopen() {
    const int kMaxReopenTries = 30;  // one a second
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
    return tally->reopened > 0 && !g_interrupted;
  }
};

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
  s += scenarioSummary(o.scenarios);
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
  if (o.board_m > 0)
    add("board       %dx%d squares of %.3f m: started after %ld frames without it, started again %ld times when lost\n",
        o.board_x, o.board_y, o.board_m, t.marker_wait, t.marker_restarts);
  if (o.marker_m > 0)
    add("marker      %.3f m: started after %ld frames without it, started again %ld times when lost\n",
        o.marker_m, t.marker_wait, t.marker_restarts);
  add("tracked     %s of processed frames (%ld lost, their poses left out of trajectory.tum)\n",
      percent(t.processed - t.lost, t.processed).c_str(), t.lost);
  constexpr std::size_t kEventsListed = 20;  // a long run's summary stays readable
  for (std::size_t k = 0; k < t.events.size() && k < kEventsListed; ++k) {
    const RunTally::Event& e = t.events[k];
    if (e.state == TrackingState::kLost)
      add("lost        frame %ld (%.3f s)\n", e.frame, e.t);
    else
      add("relocalised frame %ld (%.3f s), %d inliers\n", e.frame, e.t, e.inliers);
  }
  if (t.events.size() > kEventsListed)
    add("            ... and %zu more losses and relocalisations (frames.csv has them all)\n",
        t.events.size() - kEventsListed);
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

// What happens to each frame of the run: the engine's metric start and
// results go to the output files, the tally and the progress line.
class RunSink {
 public:
  RunSink(const RunOptions& o, const RunSource& src, const EngineParams<S>& params,
          Engine<Cfg>& engine, RunOutputs& out, ProblemDump& dump, RunTally* tally,
          MarkerStart<S>* marker)
      : o_(o), src_(src), params_(params), engine_(engine), out_(out), dump_(dump), tally_(*tally),
        marker_(marker) {
    for (const ReferencePoint<double>& r : src.references) {
      ReferencePoint<S> p;
      p.X_W = r.X_W.cast<S>();
      p.uv = r.uv.cast<S>();
      refs_.push_back(p);
    }
    progress_ = !o.quiet && isatty(STDERR_FILENO);
    total_ = o.max_frames > 0 && src.total_frames > 0 ? std::min<long>(o.max_frames, src.total_frames)
                                                       : (o.max_frames > 0 ? o.max_frames : src.total_frames);
  }
  bool progress() const { return progress_; }

  // The metric start (Algorithm 2) and the first rows of the files. With
  // --marker, kNotFound until the marker is seen well enough to give a pose
  // (one poor view is no reason to stop); each frame looked at is a row
  // "waiting" of frames.csv with the reason, and no pose. Anything else
  // that fails (a frame of the wrong size) stops the run, as without it.
  Status init(const Frame& frame) {
    ++tally_.acquired;
    Status st;
    if (marker_ != nullptr) {
      ReferencePoint<S> corners[4];
      st = marker_->find(frame.image, corners);
      if (st == Status::kOk) st = engine_.init(castIntrinsics<S>(src_.calibration), params_, frame, corners, 4);
      if (st != Status::kOk) {
        if (!MarkerStart<S>::worthWaiting(st)) return st;
        ++tally_.marker_wait;
        FrameRow row;
        row.index = tally_.acquired - 1;
        row.t = double(frame.timestamp_ns) * 1e-9;
        row.status = toString(st);
        row.state = "waiting";
        out_.writeFrame(row);
        return Status::kNotFound;
      }
    } else {
      st = engine_.init(castIntrinsics<S>(src_.calibration), params_, frame, refs_.data(), int(refs_.size()));
      if (st != Status::kOk) return st;
    }
    const double t0 = double(frame.timestamp_ns) * 1e-9;
    if (dump_.file) engine_.setProblemSink(&ProblemDump::sink, &dump_);
    tally_.estimate.push_back(stampedPose<S>(t0, engine_.filter().pose().r_WC,
                                             engine_.filter().pose().q_WC));
    out_.writePose(tally_.estimate.back());
    FrameRow init_row;
    init_row.index = tally_.acquired - 1;
    init_row.t = t0;
    init_row.status = toString(Status::kOk);
    init_row.state = "init";
    init_row.features = engine_.mapFeatureCount();
    init_row.candidates = engine_.candidateCount();
    out_.writeFrame(init_row);
    recordMapPoints(engine_, &tally_);
    started_ = true;
    return Status::kOk;
  }

  bool wantFrame() const { return !g_interrupted && (o_.max_frames < 0 || tally_.acquired < o_.max_frames); }
  bool started() const { return started_; }

  // A corrupt frame is skipped and counted; anything else stops the run.
  bool acquireFailed(Status st) {
    if (!started_) {
      if (st != Status::kBadData) return false;
      ++tally_.acquired;
      ++tally_.skipped;
      std::fprintf(stderr, "didslam run: bad frame skipped: %s\n", src_.last_error().c_str());
      return true;
    }
    FrameRow row;
    row.index = tally_.acquired++;
    row.status = toString(st);
    out_.writeFrame(row);
    if (st == Status::kBadData) {
      ++tally_.skipped;
      if (!o_.quiet) std::fprintf(stderr, "\ndidslam run: bad frame skipped: %s\n", src_.last_error().c_str());
      return true;
    }
    tally_.stop_reason = std::string("source: ") + toString(st) +
                         (src_.last_error().empty() ? "" : ": " + src_.last_error());
    return false;
  }

  void processed(const Frame& frame, const FrameResult<S>& r) {
    FrameRow row;
    row.index = tally_.acquired++;
    row.t = double(frame.timestamp_ns) * 1e-9;
    row.status = toString(r.status);
    if (r.status != Status::kOk) {  // refused (wrong size, time backwards): engine unchanged
      ++tally_.refused;
      out_.writeFrame(row);
      return;
    }
    fillRow(r, &row);
    out_.writeFrame(row);
    noteEvent(row, r.state, r.reloc_inliers);
    if (r.state == TrackingState::kLost || r.state == TrackingState::kReset) {
      // Not a measurement: a frozen pose nobody should evaluate (SPEC §8a).
      ++tally_.lost;
      out_.writeLost(row.t);
    } else {
      const StampedPose p = stampedPose<S>(row.t, r.pose.r_WC, r.pose.q_WC);
      tally_.estimate.push_back(p);
      out_.writePose(p);
    }
    recordMapPoints(engine_, &tally_);
    count(r);
    report(row.index, r);
  }

 private:
  // A loss is its first lost frame; a relocalisation, the frame it came back.
  void noteEvent(const FrameRow& row, TrackingState state, int inliers) {
    const bool lost = state == TrackingState::kLost || state == TrackingState::kReset;
    if (lost && !lost_) tally_.events.push_back({row.index, row.t, TrackingState::kLost, 0});
    if (state == TrackingState::kRelocalised)
      tally_.events.push_back({row.index, row.t, state, inliers});
    lost_ = lost;
  }

  static void fillRow(const FrameResult<S>& r, FrameRow* row) {
    row->state = toString(r.state);
    row->predicted = r.predicted;
    row->searched = r.searched;
    row->matched = r.matched;
    row->rejected = r.rejected;
    row->features = r.features;
    row->candidates = r.candidates;
    row->initialised = r.initialised;
    row->removed = r.removed;
    row->evaluated = r.validator_evaluated;
    row->times = r.times;
    row->search_sigma_px = r.search_sigma_px;
    row->unsupported = r.unsupported ? 1 : 0;
    row->reloc_pairs = r.reloc_pairs;
    row->reloc_inliers = r.reloc_inliers;
    row->widened = r.widened ? 1 : 0;
  }

  void count(const FrameResult<S>& r) {
    RunTally& t = tally_;
    ++t.processed;
    t.sum_t += r.times.total_us;
    t.sum_t2 += r.times.total_us * r.times.total_us;
    t.max_t = std::max(t.max_t, double(r.times.total_us));
    t.matched += r.matched;
    t.features += r.features;
    if (r.matched > 0) ++t.r_hist[r.rejected < 3 ? r.rejected : 3];
  }

  // The progress bar on a terminal, else a line every 50 frames.
  void report(long index, const FrameResult<S>& r) const {
    if (progress_) {
      if (tally_.acquired % 5 == 0) showProgress(tally_.acquired, total_, tally_.sum_t / double(tally_.processed));
    } else if (!o_.quiet && index % 50 == 0) {
      std::printf("frame %5ld  %-8s features %2d candidates %2d matched %2d rejected %d  %7.0f us\n",
                  index, toString(r.state), r.features, r.candidates, r.matched, r.rejected,
                  r.times.total_us);
    }
  }

  const RunOptions& o_;
  const RunSource& src_;
  const EngineParams<S>& params_;
  Engine<Cfg>& engine_;
  RunOutputs& out_;
  ProblemDump& dump_;
  RunTally& tally_;
  std::vector<ReferencePoint<S>> refs_;
  MarkerStart<S>* marker_;  // null without --marker
  bool progress_ = false;
  bool lost_ = false;  // the previous frame was lost
  long total_ = -1;
  bool started_ = false;  // the metric start is done
};

std::string syntheticDescription(const sim::SyntheticCameraConfig& c) {
  return std::string("built-in synthetic sequence, ") +
         (c.trajectory == sim::TrajectoryKind::kRail       ? "rail"
          : c.trajectory == sim::TrajectoryKind::kHandHeld ? "hand-held"
                                                            : "sweep") +
         ", " +
         std::to_string(c.width) + "x" + std::to_string(c.height) + ", " +
         std::to_string(c.frame_count) + " frames" +
         (c.switches.moving_object ? ", moving object" : "") +
         (c.switches.repeated_pattern ? ", repeated pattern" : "") +
         (c.switches.specular_flicker ? ", flicker" : "");
}

// The source the options name, started.
bool openRunSource(const RunOptions& o, RunSource* src, std::string* error) {
  if (!o.dataset.empty() || !o.camera.empty()) {
    bool opened;
    if (!o.dataset.empty()) {
      opened = openDatasetSource(o.dataset, o.calib, o.refs, o.fps > 0 ? o.fps : 30.0, !o.startsFromMarker(),
                                 src, error);
    } else {
      CameraRequest req;
      req.fps = o.fps;
      opened = openCameraSource(o.camera, o.calib, o.refs, req, !o.startsFromMarker(), src, error);
    }
    if (opened && o.readout_s >= 0) src->calibration.readout_s = o.readout_s;
    return opened;
  }
  if (!openSyntheticSource(o.synthetic, src, error)) return false;
  src->description = syntheticDescription(o.synthetic);
  return true;
}

// The files of --out (and the synthetic ground truth) and --dump-problems.
bool openRunFiles(const RunOptions& o, const RunSource& src, RunOutputs* out, ProblemDump* dump,
                  std::string* error) {
  if (!out->open(o.out, error)) return false;
  if (o.dataset.empty() && o.camera.empty() && !out->writeTum("groundtruth.tum", src.ground_truth, error))
    return false;
  if (o.dump_problems.empty()) return true;
  dump->file = std::fopen(o.dump_problems.c_str(), "w");
  if (dump->file) return true;
  *error = o.dump_problems + ": cannot write: " + std::strerror(errno);
  return false;
}

// Where --marker puts the marker in W: --marker-at, else the origin, or on
// the synthetic sequence where the room has it (so that its ground truth
// applies).
Vec3<double> markerCentre(const RunOptions& o) {
  if (o.marker_at_given) return o.marker_at;
  if (!o.dataset.empty() || !o.camera.empty()) return Vec3<double>::Zero();
  Vec3<double> corners_W[4];
  sim::Scene::markerCorners(corners_W);
  return 0.25 * (corners_W[0] + corners_W[1] + corners_W[2] + corners_W[3]);
}

// The frames, from the metric start to the end of the source, Ctrl-C or
// --max-frames. 0, or 1 when the run could not start (reason printed).
int runFrames(RunOptions& o, RunSource& src, const EngineParams<S>& params, RunOutputs& out,
              ProblemDump& dump, RunTally* tally) {
  static Engine<Cfg> engine;  // about a megabyte: not on the stack
  static MarkerStart<S> marker;  // both detectors, about 40 KiB
  std::string error;
  if ((o.marker_m > 0 && !marker.init(src.calibration, o.marker_m, markerCentre(o), params.sigma_px, &error)) ||
      (o.board_m > 0 && !marker.initBoard(src.calibration, o.board_x, o.board_y, o.board_m, params.sigma_px, &error))) {
    std::fprintf(stderr, "didslam run: %s\n", error.c_str());
    return 1;
  }
  MarkerStart<S>* marker_start = o.startsFromMarker() ? &marker : nullptr;
  RunSink sink(o, src, params, engine, out, dump, tally, marker_start);
  MarkerRestartingEngine<Engine<Cfg>> restarting{engine, marker_start, params, &tally->marker_restarts};
  // The scenarios' frame buffer, once, from the source's size.
  FrameDisturbance& disturbance = o.scenarios.frames;  // counts what it applied
  std::vector<std::uint8_t> disturbed(disturbance.bufferBytes(src.calibration.width, src.calibration.height));
  disturbance.setBuffer(disturbed.data(), disturbed.size());
  const CameraIntrinsics<double>& k = src.calibration;
  disturbance.setPinhole(k.fx, k.fy, k.cx, k.cy);
  PolicySource source{src, tally, &disturbance};
  g_interrupted = 0;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::printf("didslam run: %s; validator %s; output %s/\n", src.description.c_str(),
              toString(params.validator), out.dir().c_str());
  const FrameLoopOutcome end = runFrameLoop(source, restarting, sink, 1000);
  tally->interrupted = g_interrupted != 0;
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (end.end == FrameLoopEnd::kNoFirstFrame) {
    std::fprintf(stderr, "didslam run: no first frame: %s%s%s\n", toString(end.status),
                 src.last_error().empty() ? "" : ": ", src.last_error().c_str());
    return 1;
  }
  if (end.end == FrameLoopEnd::kInitFailed && marker_start != nullptr && end.status == Status::kNotFound) {
    std::fprintf(stderr, "didslam run: the %s was never seen well enough to start (%ld frames "
                         "looked at; check %s and --calib)\n", o.board_m > 0 ? "board" : "marker",
                 tally->marker_wait, o.board_m > 0 ? "--board" : "--marker");
    return 1;
  }
  if (end.end == FrameLoopEnd::kInitFailed) {
    std::fprintf(stderr, "didslam run: metric start failed: %s (check %s and --calib)\n",
                 toString(end.status), o.board_m > 0 ? "--board" : (o.marker_m > 0 ? "--marker" : "--refs"));
    return 1;
  }
  if (end.end == FrameLoopEnd::kStopped && !sink.started()) {
    std::fprintf(stderr, "didslam run: stopped before the %s was seen (%ld frames looked at)\n",
                 o.board_m > 0 ? "board" : "marker", tally->marker_wait);
    return 1;
  }
  if (sink.progress()) std::fprintf(stderr, "\n");
  return 0;
}

// The plot of trajectory.svg: the estimate, the ground truth, the map.
bool writePlot(const RunSource& src, const EngineParams<S>& params, const RunTally& tally,
               const RunOutputs& out, std::string* error) {
  TrajectoryPlot plot;
  plot.title = src.description + ", " + toString(params.validator);
  for (const StampedPose& p : tally.estimate) plot.estimate.push_back(p.r_WC);
  for (const StampedPose& p : src.ground_truth) plot.ground_truth.push_back(p.r_WC);
  for (const auto& kv : tally.map_points) plot.map_points.push_back(kv.second);
  return writeTrajectorySvg(out.path("trajectory.svg"), plot, error);
}

// The summary on stdout and in summary.txt, the plot; the exit status.
int reportRun(const RunOptions& o, const RunSource& src, const EngineParams<S>& params,
              const RunTally& tally, RunOutputs& out) {
  std::string error;
  bool files_ok = out.close(&error);
  if (!files_ok) std::fprintf(stderr, "didslam run: %s\n", error.c_str());
  TrajectoryErrors errors;
  std::string eval_error;
  bool evaluated = false;
  if (!src.ground_truth.empty())
    evaluated = evaluateTrajectory(src.ground_truth, tally.estimate, 0.02, 1.0, &errors, &eval_error);
  const std::string summary = summarise(o, src, params, tally, evaluated ? &errors : nullptr, eval_error);
  std::fputs(summary.c_str(), stdout);
  if (!out.writeText("summary.txt", summary, &error)) {
    std::fprintf(stderr, "didslam run: %s\n", error.c_str());
    files_ok = false;
  }
  if (!writePlot(src, params, tally, out, &error)) {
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

}  // namespace

int runCommand(int argc, char** argv) {
  RunOptions o;
  if (const auto parsed = parseRunOptions(argc, argv, &o); parsed != OptionParser::Parsed::kOk)
    return exitStatusOf(parsed);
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
  RunOutputs out;
  ProblemDump dump;
  if (!openRunSource(o, &src, &error) || !openRunFiles(o, src, &out, &dump, &error)) {
    std::fprintf(stderr, "didslam run: %s\n", error.c_str());
    return 1;
  }
  RunTally tally;
  const int started = runFrames(o, src, params, out, dump, &tally);
  if (dump.file) std::fclose(dump.file);
  if (started != 0) return started;
  return reportRun(o, src, params, tally, out);
}
