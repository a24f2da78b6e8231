// The figure of a run (run_plot.hpp).
#include "run_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "plot_raster.hpp"
#include "png_writer.hpp"

namespace didslam::tool {

namespace {

bool readTum(const std::string& path, std::vector<StampedPose>* out, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = path + ": cannot read";
    return false;
  }
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    StampedPose p;
    double qx, qy, qz, qw;
    if (!(s >> p.t >> p.r_WC.x() >> p.r_WC.y() >> p.r_WC.z() >> qx >> qy >> qz >> qw)) {
      *error = path + ":" + std::to_string(n) + ": not 't tx ty tz qx qy qz qw'";
      return false;
    }
    p.q_WC = Eigen::Quaterniond(qw, qx, qy, qz);
    out->push_back(p);
  }
  return true;
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::string f;
  std::istringstream s(line);
  while (std::getline(s, f, ',')) fields.push_back(f);
  return fields;
}

bool readFrames(const std::string& path, std::vector<RunPlotData::FrameCounts>* out,
                std::string* error) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) {
    *error = path + ": cannot read";
    return false;
  }
  const std::vector<std::string> header = splitCsv(line);
  auto column = [&](const char* name) {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : int(it - header.begin());
  };
  const int c_t = column("time_s"), c_status = column("status"), c_state = column("state");
  const int c_m = column("matched"), c_r = column("rejected");
  if (c_t < 0 || c_status < 0 || c_state < 0 || c_m < 0 || c_r < 0) {
    *error = path + ":1: not a frames.csv header";
    return false;
  }
  const int need = std::max({c_t, c_status, c_state, c_m, c_r});
  for (int n = 2; std::getline(in, line); ++n) {
    const std::vector<std::string> f = splitCsv(line);
    if (int(f.size()) <= need) {
      if (!in.eof()) {
        *error = path + ":" + std::to_string(n) + ": too few columns";
        return false;
      }
      break;  // a row cut short by an interrupted run
    }
    if (f[c_status] != "ok" || f[c_state].empty()) continue;  // refused or not acquired
    RunPlotData::FrameCounts row;
    row.t = std::atof(f[c_t].c_str());
    row.matched = std::atoi(f[c_m].c_str());
    row.rejected = std::atoi(f[c_r].c_str());
    row.ok = f[c_state] == "ok" || f[c_state] == "init";
    out->push_back(row);
  }
  return true;
}

// The two world axes along which the points spread most, in index order.
void mainAxes(const std::vector<StampedPose>& poses, int* a, int* b) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const StampedPose& p : poses) {
    lo = lo.cwiseMin(p.r_WC);
    hi = hi.cwiseMax(p.r_WC);
  }
  const Eigen::Vector3d extent =
      poses.empty() ? Eigen::Vector3d(1, 1, 0) : Eigen::Vector3d(hi - lo);
  int least = 0;
  for (int k = 1; k < 3; ++k)
    if (extent(k) < extent(least)) least = k;
  *a = least == 0 ? 1 : 0;
  *b = least == 2 ? 1 : 2;
}

void trajectoryPanel(Canvas* canvas, const RunPlotData& d) {
  const std::vector<StampedPose>& ref = d.ground_truth.empty() ? d.estimate : d.ground_truth;
  int a = 0, b = 1;
  mainAxes(ref, &a, &b);
  Panel p;
  p.left = 100;
  p.top = 80;
  p.right = 560;
  p.bottom = 720;
  // The range of the reference path; a diverged estimate is clipped, not
  // allowed to shrink the ground truth to a dot.
  auto range = [&](const std::vector<StampedPose>& poses, int k, double* lo, double* hi) {
    for (const StampedPose& q : poses) {
      *lo = std::min(*lo, q.r_WC(k));
      *hi = std::max(*hi, q.r_WC(k));
    }
  };
  double ax_lo = 1e300, ax_hi = -1e300, bx_lo = 1e300, bx_hi = -1e300;
  range(ref, a, &ax_lo, &ax_hi);
  range(ref, b, &bx_lo, &bx_hi);
  if (!d.ground_truth.empty()) {
    const double reach = std::max({ax_hi - ax_lo, bx_hi - bx_lo, 0.1});
    double e_lo = ax_lo, e_hi = ax_hi, f_lo = bx_lo, f_hi = bx_hi;
    range(d.estimate, a, &e_lo, &e_hi);
    range(d.estimate, b, &f_lo, &f_hi);
    ax_lo = std::max(e_lo, ax_lo - reach);
    ax_hi = std::min(e_hi, ax_hi + reach);
    bx_lo = std::max(f_lo, bx_lo - reach);
    bx_hi = std::min(f_hi, bx_hi + reach);
  }
  if (!(ax_hi > ax_lo)) ax_lo -= 0.5, ax_hi += 0.5;
  if (!(bx_hi > bx_lo)) bx_lo -= 0.5, bx_hi += 0.5;
  const double margin = 0.05 * std::max(ax_hi - ax_lo, bx_hi - bx_lo);
  p.x_min = ax_lo - margin;
  p.x_max = ax_hi + margin;
  p.y_min = bx_lo - margin;
  p.y_max = bx_hi + margin;
  p.equalAspect();
  const char* names[3] = {"x [m]", "y [m]", "z [m]"};
  p.drawAxes(canvas, names[a], names[b]);
  auto draw = [&](const std::vector<StampedPose>& poses, std::uint8_t c) {
    std::vector<double> xs, ys;
    for (const StampedPose& q : poses) {
      xs.push_back(q.r_WC(a));
      ys.push_back(q.r_WC(b));
    }
    p.polyline(canvas, xs, ys, c, 3);
  };
  auto start = [&](const std::vector<StampedPose>& poses, std::uint8_t c) {
    if (poses.empty()) return;
    const int x = int(std::lround(p.px(poses[0].r_WC(a))));
    const int y = int(std::lround(p.py(poses[0].r_WC(b))));
    if (x >= p.left && x <= p.right && y >= p.top && y <= p.bottom)
      canvas->fillRect(x - 5, y - 5, x + 5, y + 5, c);
  };
  draw(d.ground_truth, kBlack);
  draw(d.estimate, kBlue);
  start(d.ground_truth, kBlack);  // over the lines
  start(d.estimate, kBlue);
  // Legend, above the panel.
  int x = p.left;
  canvas->fillRect(x, 42, x + 24, 44, kBlack);
  canvas->text(x + 30, 37, "ground truth", kBlack);
  x += 30 + Canvas::textWidth("ground truth") + 24;
  canvas->fillRect(x, 42, x + 24, 44, kBlue);
  canvas->text(x + 30, 37, "estimate (square: start)", kBlue);
}

void errorPanel(Canvas* canvas, const RunPlotData& d, double t0) {
  Panel p;
  p.left = 700;
  p.top = 80;
  p.right = 1170;
  p.bottom = 340;
  std::vector<double> ts, es;
  double sum2 = 0;
  for (const auto& [gi, ei] : associateByTime(d.ground_truth, d.estimate, 0.02)) {
    ts.push_back(d.estimate[std::size_t(ei)].t - t0);
    es.push_back((d.estimate[std::size_t(ei)].r_WC - d.ground_truth[std::size_t(gi)].r_WC).norm());
    sum2 += es.back() * es.back();
  }
  p.x_min = 0;
  p.x_max = d.frames.empty() ? 1 : std::max(1e-3, d.frames.back().t - t0);
  p.y_min = 0;
  p.y_max = es.empty() ? 1 : std::max(1e-3, 1.1 * *std::max_element(es.begin(), es.end()));
  char label[96];
  if (es.empty()) {
    std::snprintf(label, sizeof label, "position error [m]");
  } else {
    std::snprintf(label, sizeof label, "position error [m] (raw), rms %.3f m",
                  std::sqrt(sum2 / double(es.size())));
  }
  p.drawAxes(canvas, "t [s]", label);
  if (es.empty()) {
    const std::string s = "no ground truth";
    canvas->text((p.left + p.right - Canvas::textWidth(s)) / 2, (p.top + p.bottom) / 2 - 7, s,
                 kGrey);
  }
  p.polyline(canvas, ts, es, kRed, 2);
}

void countsPanel(Canvas* canvas, const RunPlotData& d, double t0) {
  Panel p;
  p.left = 700;
  p.top = 440;
  p.right = 1170;
  p.bottom = 720;
  int most = 5;
  for (const auto& f : d.frames) most = std::max(most, f.matched);
  p.x_min = 0;
  p.x_max = d.frames.empty() ? 1 : std::max(1e-3, d.frames.back().t - t0);
  p.y_min = 0;
  p.y_max = 1.1 * most;
  // Frames not tracked "ok" shaded; then the grid over them.
  const int bar =
      std::max(1, int((p.right - p.left) / std::max<std::size_t>(1, d.frames.size())) - 1);
  for (std::size_t i = 0; i < d.frames.size(); ++i)
    if (!d.frames[i].ok) {  // up to the next frame
      const int x0 = int(std::lround(p.px(d.frames[i].t - t0)));
      const int x1 = i + 1 < d.frames.size() ? int(std::lround(p.px(d.frames[i + 1].t - t0)))
                                             : x0 + bar;
      canvas->fillRect(x0, p.top + 1, std::min(x1, p.right - 1), p.bottom - 1, kShade);
    }
  p.drawAxes(canvas, "t [s]", "");
  int x = p.left;
  canvas->text(x, p.top - 22, "matched", kBlue);
  x += Canvas::textWidth("matched ");
  canvas->text(x, p.top - 22, "rejected", kRed);
  x += Canvas::textWidth("rejected ");
  canvas->text(x, p.top - 22, "per frame,", kBlack);
  x += Canvas::textWidth("per frame, ");
  canvas->text(x, p.top - 22, "shade: not ok", kOrange);
  std::vector<double> ts, ms;
  for (const auto& f : d.frames) {
    ts.push_back(f.t - t0);
    ms.push_back(f.matched);
    if (f.rejected > 0) {
      const int bx = int(std::lround(p.px(f.t - t0)));
      canvas->fillRect(bx - bar / 2, int(std::lround(p.py(f.rejected))), bx + bar / 2, p.bottom - 1,
                       kRed);
    }
  }
  p.polyline(canvas, ts, ms, kBlue, 2);
}

}  // namespace

bool readRunPlotData(const std::string& run_dir, const std::string& gt_path, RunPlotData* out,
                     std::string* error) {
  out->title = "didslam run: " + run_dir;
  if (!readTum(run_dir + "/trajectory.tum", &out->estimate, error)) return false;
  if (!readFrames(run_dir + "/frames.csv", &out->frames, error)) return false;
  std::string gt = gt_path;
  std::error_code ec;
  if (gt.empty() && std::filesystem::exists(run_dir + "/groundtruth.tum", ec))
    gt = run_dir + "/groundtruth.tum";
  return gt.empty() || readTum(gt, &out->ground_truth, error);
}

bool writeRunPlot(const std::string& path, const RunPlotData& data, std::string* error) {
  Canvas canvas(kRunPlotWidth, kRunPlotHeight);
  canvas.text(20, 8, data.title, kBlack);
  const double t0 = !data.frames.empty() ? data.frames.front().t
                    : !data.estimate.empty() ? data.estimate.front().t : 0.0;
  trajectoryPanel(&canvas, data);
  errorPanel(&canvas, data, t0);
  countsPanel(&canvas, data, t0);
  return writePng(path, canvas.image(), error);
}

bool plotRunFolder(const std::string& run_dir, const std::vector<StampedPose>& ground_truth,
                   std::string* error) {
  RunPlotData data;
  if (!readRunPlotData(run_dir, "", &data, error)) return false;
  if (!ground_truth.empty()) data.ground_truth = ground_truth;
  return writeRunPlot(run_dir + "/run.png", data, error);
}

}  // namespace didslam::tool
