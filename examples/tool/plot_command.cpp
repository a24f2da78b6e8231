// `didslam plot`: run.png (run_plot.hpp) from the output folder of a run.
#include <cstdio>
#include <cstring>
#include <string>

#include "commands.hpp"
#include "run_plot.hpp"

using namespace didslam::tool;

int plotCommand(int argc, char** argv) {
  std::string run_dir, gt, out;
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::printf(
          "usage: didslam plot --run DIR [--gt FILE] [--out FILE]\n"
          "Draws DIR/run.png (or FILE) from DIR/trajectory.tum and DIR/frames.csv of\n"
          "`didslam run`: the trajectory against the ground truth seen from above (metres),\n"
          "the position error over time (no alignment), and matched and rejected pairs per\n"
          "frame. --gt: a TUM ground truth (default DIR/groundtruth.tum when present).\n");
      return 0;
    } else if (std::strcmp(argv[i], "--run") == 0 && has_value) {
      run_dir = argv[++i];
    } else if (std::strcmp(argv[i], "--gt") == 0 && has_value) {
      gt = argv[++i];
    } else if (std::strcmp(argv[i], "--out") == 0 && has_value) {
      out = argv[++i];
    } else {
      std::fprintf(stderr, "didslam plot: unknown or incomplete option '%s' (try --help)\n",
                   argv[i]);
      return 2;
    }
  }
  if (run_dir.empty()) {
    std::fprintf(stderr, "didslam plot: --run DIR is required (try --help)\n");
    return 2;
  }
  if (out.empty()) out = run_dir + "/run.png";
  RunPlotData data;
  std::string error;
  if (!readRunPlotData(run_dir, gt, &data, &error)) {
    std::fprintf(stderr, "didslam plot: %s\n", error.c_str());
    return 2;
  }
  if (!writeRunPlot(out, data, &error)) {
    std::fprintf(stderr, "didslam plot: %s\n", error.c_str());
    return 1;
  }
  std::printf("didslam plot: %s (%zu poses, %zu ground-truth poses, %zu frames)\n", out.c_str(),
              data.estimate.size(), data.ground_truth.size(), data.frames.size());
  return 0;
}
