// `didslam run`: the engine on the built-in synthetic sequence (the
// synthetic camera of port_sim: a textured room, a marker whose corners are
// the reference points, exact ground truth), printing the trajectory error,
// the r histogram (paper Table 1) and the time per frame.
#include <didslam/engine.hpp>
#include <didslam/sim/synthetic_camera.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "commands.hpp"

using namespace didslam;

namespace {

using Cfg = ConfigF;
using S = Cfg::Scalar;

std::int64_t steadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void runHelp(std::FILE* out) {
  std::fprintf(out,
               "usage: didslam run [--validator hohct|jcbb|ic|none] [--max-frames N]\n"
               "                   [--trajectory rail|handheld] [--moving-object]\n"
               "                   [--repeated-pattern] [--flicker] [--seed N] [--quiet]\n"
               "Runs the engine on the built-in synthetic sequence (424x240 at 15 fps) and\n"
               "prints the position error against its exact ground truth, the r histogram\n"
               "and the time per frame.\n");
}

bool parseLong(const char* s, long lo, long hi, long* out) {
  char* end = nullptr;
  const long v = std::strtol(s, &end, 10);
  if (end == s || *end != '\0' || v < lo || v > hi) return false;
  *out = v;
  return true;
}

}  // namespace

int runCommand(int argc, char** argv) {
  sim::SyntheticCameraConfig sc;
  sc.frame_count = 300;
  EngineParams<S> params;
  bool quiet = false;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const bool has_value = i + 1 < argc;
    long v = 0;
    if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0) {
      runHelp(stdout);
      return 0;
    } else if (std::strcmp(a, "--validator") == 0 && has_value) {
      const char* m = argv[++i];
      if (std::strcmp(m, "hohct") == 0) params.validator = ValidationMethod::kHohct;
      else if (std::strcmp(m, "jcbb") == 0) params.validator = ValidationMethod::kJcbb;
      else if (std::strcmp(m, "ic") == 0) params.validator = ValidationMethod::kIndividual;
      else if (std::strcmp(m, "none") == 0) params.validator = ValidationMethod::kNone;
      else {
        std::fprintf(stderr, "didslam run: --validator takes hohct, jcbb, ic or none\n");
        return 2;
      }
    } else if (std::strcmp(a, "--max-frames") == 0 && has_value) {
      if (!parseLong(argv[++i], 2, 1000000, &v)) {
        std::fprintf(stderr, "didslam run: --max-frames takes a whole number from 2 to 1000000\n");
        return 2;
      }
      sc.frame_count = int(v);
    } else if (std::strcmp(a, "--trajectory") == 0 && has_value) {
      const char* t = argv[++i];
      if (std::strcmp(t, "rail") == 0) sc.trajectory = sim::TrajectoryKind::kRail;
      else if (std::strcmp(t, "handheld") == 0) sc.trajectory = sim::TrajectoryKind::kHandHeld;
      else {
        std::fprintf(stderr, "didslam run: --trajectory takes rail or handheld\n");
        return 2;
      }
    } else if (std::strcmp(a, "--seed") == 0 && has_value) {
      if (!parseLong(argv[++i], 0, 2147483647L, &v)) {
        std::fprintf(stderr, "didslam run: --seed takes a whole number from 0 to 2147483647\n");
        return 2;
      }
      sc.seed = std::uint64_t(v);
    } else if (std::strcmp(a, "--moving-object") == 0) {
      sc.switches.moving_object = true;
    } else if (std::strcmp(a, "--repeated-pattern") == 0) {
      sc.switches.repeated_pattern = true;
    } else if (std::strcmp(a, "--flicker") == 0) {
      sc.switches.specular_flicker = true;
    } else if (std::strcmp(a, "--quiet") == 0) {
      quiet = true;
    } else {
      std::fprintf(stderr, "didslam run: unknown or incomplete option '%s' (try --help)\n", a);
      return 2;
    }
  }
  params.clock_ns = steadyNs;
  // The synthetic room is a few metres across and the rail 1 m long: a
  // baseline of 5 cm gives the 5° parallax the paper asks for at ~0.6 m.
  params.b_min = S(0.05);

  static std::uint8_t buffer[Cfg::kMaxImageWidth * Cfg::kMaxImageHeight];
  static sim::SyntheticCamera camera(sc, buffer, sizeof buffer);
  static Engine<Cfg> engine;
  Status st = camera.open();
  if (st == Status::kOk) {
    CameraRequest req;
    req.width = sc.width;
    req.height = sc.height;
    req.fps = sc.fps;
    CameraFormat fmt;
    st = camera.configure(req, &fmt);
  }
  if (st == Status::kOk) st = camera.start();
  if (st != Status::kOk) {
    std::fprintf(stderr, "didslam run: synthetic camera: %s\n", toString(st));
    return 1;
  }
  const CameraIntrinsics<S> k = castIntrinsics<S>(camera.intrinsics());
  ReferencePoint<double> refs_d[8];
  const int n_refs = camera.referencePoints(refs_d, 8);
  ReferencePoint<S> refs[8];
  for (int j = 0; j < n_refs; ++j) {
    refs[j].X_W = refs_d[j].X_W.cast<S>();
    refs[j].uv = refs_d[j].uv.cast<S>();
  }

  Frame frame;
  st = camera.acquire(1000, &frame);
  if (st != Status::kOk) {
    std::fprintf(stderr, "didslam run: no first frame: %s\n", toString(st));
    return 1;
  }
  st = engine.init(k, params, frame, refs, n_refs);
  static_cast<void>(camera.release());
  if (st != Status::kOk) {
    std::fprintf(stderr, "didslam run: metric start failed: %s\n", toString(st));
    return 1;
  }
  std::printf("didslam run: synthetic %s trajectory, %dx%d at %.0f fps, %d frames, validator %s%s%s%s\n",
              sc.trajectory == sim::TrajectoryKind::kRail ? "rail" : "hand-held", sc.width,
              sc.height, sc.fps, sc.frame_count, toString(params.validator),
              sc.switches.moving_object ? ", moving object" : "",
              sc.switches.repeated_pattern ? ", repeated pattern" : "",
              sc.switches.specular_flicker ? ", flicker" : "");

  long r_hist[4] = {0, 0, 0, 0};
  double sum_err2 = 0, max_err = 0, sum_t = 0, sum_t2 = 0, path = 0;
  long frames = 0, matched = 0, features = 0;
  Pose<double> prev_gt;
  static_cast<void>(camera.groundTruth(0, &prev_gt));
  for (;;) {
    st = camera.acquire(1000, &frame);
    if (st == Status::kEndOfStream) break;
    if (st != Status::kOk) {
      std::fprintf(stderr, "didslam run: camera: %s\n", toString(st));
      return 1;
    }
    const FrameResult<S> r = engine.processFrame(frame);
    const int index = int(frame.sequence);
    static_cast<void>(camera.release());
    if (r.status != Status::kOk) {
      std::fprintf(stderr, "didslam run: frame %d refused: %s\n", index, toString(r.status));
      continue;
    }
    Pose<double> gt;
    if (camera.groundTruth(index, &gt) != Status::kOk) continue;
    const double err = (r.pose.r_WC.cast<double>() - gt.r_WC).norm();
    path += (gt.r_WC - prev_gt.r_WC).norm();
    prev_gt = gt;
    sum_err2 += err * err;
    if (err > max_err) max_err = err;
    sum_t += r.times.total_us;
    sum_t2 += r.times.total_us * r.times.total_us;
    ++frames;
    matched += r.matched;
    features += r.features;
    if (r.matched > 0) ++r_hist[r.rejected < 3 ? r.rejected : 3];
    if (!quiet && (index % 50 == 0))
      std::printf("frame %4d  %-8s features %2d candidates %2d matched %2d rejected %d  "
                  "error %6.1f mm  %6.0f us\n",
                  index, toString(r.state), r.features, r.candidates, r.matched, r.rejected,
                  1e3 * err, r.times.total_us);
  }
  if (frames == 0) {
    std::fprintf(stderr, "didslam run: no frames processed\n");
    return 1;
  }
  const double mean_t = sum_t / frames;
  const double sd_t = std::sqrt(std::fmax(0.0, sum_t2 / frames - mean_t * mean_t));
  const long with_m = r_hist[0] + r_hist[1] + r_hist[2] + r_hist[3];
  std::printf("frames %ld; position error RMS %.1f mm, max %.1f mm, path %.2f m (%.2f %% of path)\n",
              frames, 1e3 * std::sqrt(sum_err2 / frames), 1e3 * max_err, path,
              path > 0 ? 100.0 * std::sqrt(sum_err2 / frames) / path : 0.0);
  std::printf("r histogram over %ld frames with matches: r=0 %.2f %%, r=1 %.2f %%, r=2 %.2f %%, r>=3 %.2f %%\n",
              with_m, with_m ? 100.0 * r_hist[0] / with_m : 0.0, with_m ? 100.0 * r_hist[1] / with_m : 0.0,
              with_m ? 100.0 * r_hist[2] / with_m : 0.0, with_m ? 100.0 * r_hist[3] / with_m : 0.0);
  std::printf("time per frame %.0f +- %.0f us; %.1f matches and %.1f features per frame\n", mean_t,
              sd_t, double(matched) / frames, double(features) / frames);
  return 0;
}
