// `didslam eval --gt FILE --est FILE`: ATE after SE(3) and Sim(3) alignment
// (Umeyama), RPE, associations by time stamp (SPEC §13), on TUM files read
// by the file port.
#include <didslam/file/tum_trajectory.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "commands.hpp"
#include "option_parser.hpp"
#include "option_values.hpp"
#include "trajectory_metrics.hpp"

using namespace didslam;
using namespace didslam::tool;

namespace {

void evalHelp(std::FILE* out) {
  std::fprintf(out,
               "usage: didslam eval --gt FILE --est FILE [--max-dt S] [--delta S]\n"
               "Compares an estimated trajectory with the ground truth, both TUM files\n"
               "('t tx ty tz qx qy qz qw', camera-to-world):\n"
               "  poses are associated by time stamp (each at most once, |dt| <= --max-dt,\n"
               "  default 0.02 s); ATE is the position RMSE without alignment, after the best\n"
               "  SE(3) alignment and after the best Sim(3) alignment (with its scale);\n"
               "  RPE compares relative motions over --delta seconds (default 1).\n");
}

bool readTrajectory(const std::string& path, std::vector<StampedPose>* out, std::string* error) {
  std::vector<file::TimedPose> poses;
  if (file::readTumTrajectory(path, &poses, error) != Status::kOk) return false;
  // The reader refuses time stamps out of order (path:line), as
  // associateByTime needs.
  for (const file::TimedPose& p : poses) out->push_back(stampedPose<double>(p.t, p.T_WC.r_WC, p.T_WC.q_WC));
  return true;
}

// --gt, --est (both required), --max-dt, --delta.
OptionParser::Parsed parseEvalOptions(int argc, char** argv, std::string* gt_path, std::string* est_path,
                                      double* max_dt, double* delta) {
  OptionParser p("didslam eval", "try --help", evalHelp);
  const auto path = [](std::string* dst) {
    return [dst](const char* v) {
      *dst = v;
      return !dst->empty();
    };
  };
  const auto seconds = [](double* dst) {
    return [dst](const char* v) {
      return parseRealNumber(v, std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max(),
                             dst);
    };
  };
  p.value("--gt", "--gt needs a path", path(gt_path));
  p.value("--est", "--est needs a path", path(est_path));
  p.value("--max-dt", "--max-dt takes a positive number of seconds", seconds(max_dt));
  p.value("--delta", "--delta takes a positive number of seconds", seconds(delta));
  const OptionParser::Parsed parsed = p.parse(argc, argv);
  if (parsed != OptionParser::Parsed::kOk || (!gt_path->empty() && !est_path->empty())) return parsed;
  p.usageError("--gt FILE and --est FILE are both required");
  return OptionParser::Parsed::kBad;
}

}  // namespace

int evalCommand(int argc, char** argv) {
  std::string gt_path, est_path;
  double max_dt = 0.02, delta = 1.0;
  if (const auto parsed = parseEvalOptions(argc, argv, &gt_path, &est_path, &max_dt, &delta);
      parsed != OptionParser::Parsed::kOk)
    return exitStatusOf(parsed);
  std::vector<StampedPose> gt, est;
  std::string error;
  if (!readTrajectory(gt_path, &gt, &error) || !readTrajectory(est_path, &est, &error)) {
    std::fprintf(stderr, "didslam eval: %s\n", error.c_str());
    return 2;
  }
  TrajectoryErrors e;
  if (!evaluateTrajectory(gt, est, max_dt, delta, &e, &error)) {
    std::fprintf(stderr, "didslam eval: %s\n", error.c_str());
    return 1;
  }
  const double pct = e.path_length_m > 0 ? 100.0 / e.path_length_m : 0.0;
  std::printf("associated  %d of %zu estimated poses with %zu ground-truth poses (|dt| <= %g s)\n",
              e.associated, est.size(), gt.size(), max_dt);
  std::printf("path        %.4f m (ground truth over the associated poses)\n", e.path_length_m);
  std::printf("ATE raw     %.6f m RMSE (%.3f %% of path), no alignment\n", e.ate_raw_rmse_m,
              e.ate_raw_rmse_m * pct);
  std::printf("ATE SE(3)   %.6f m RMSE (%.3f %% of path), max %.6f m\n", e.ate_se3_rmse_m,
              e.ate_se3_rmse_m * pct, e.ate_se3_max_m);
  std::printf("ATE Sim(3)  %.6f m RMSE, scale %.6f (scale error %+.3f %%)\n", e.ate_sim3_rmse_m,
              e.sim3_scale, 100.0 * (e.sim3_scale - 1.0));
  std::printf("RPE %.3g s   %d pairs, %.6f m RMSE, %.4f deg RMSE\n", e.rpe_delta_s, e.rpe_pairs,
              e.rpe_trans_rmse_m, e.rpe_rot_rmse_deg);
  return 0;
}
