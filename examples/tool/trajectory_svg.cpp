// SVG drawing of a trajectory (trajectory_svg.hpp): plain text, no library.
#include "trajectory_svg.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Eigenvalues>

namespace didslam::tool {

namespace {

constexpr double kPanel = 420;   // panel side, SVG units
constexpr double kMargin = 30;

struct View {
  Eigen::Vector3d axis_x, axis_y;  // world directions drawn right and up
  const char* name;
};

void polyline(std::FILE* f, const std::vector<Eigen::Vector2d>& pts, const char* colour,
              double width) {
  if (pts.size() < 2) return;
  std::fprintf(f, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"%.1f\" points=\"", colour,
               width);
  for (const Eigen::Vector2d& p : pts) std::fprintf(f, "%.1f,%.1f ", p.x(), p.y());
  std::fprintf(f, "\"/>\n");
}

// The drawing frame: the trajectory's mean, its principal axes, the half
// side of the cube drawn, and SVG units per metre.
struct Box {
  Eigen::Vector3d mean;
  Eigen::Matrix3d axes;
  double half;
  double scale;
  bool outside(const Eigen::Vector3d& p) const {
    return (axes.transpose() * (p - mean)).cwiseAbs().maxCoeff() > half;
  }
};

// One panel at (ox, oy): its frame and title, the map points inside the
// box, the ground truth and the estimate, and a scale bar.
void drawPanel(std::FILE* f, const View& view, double ox, double oy, const Box& box,
               const TrajectoryPlot& plot) {
  auto project = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = p - box.mean;
    return Eigen::Vector2d(ox + kPanel / 2 + box.scale * view.axis_x.dot(d),
                           oy + kPanel / 2 - box.scale * view.axis_y.dot(d));
  };
  std::fprintf(f,
               "<rect x=\"%.0f\" y=\"%.0f\" width=\"%.0f\" height=\"%.0f\" fill=\"none\" "
               "stroke=\"#999\"/>\n<text x=\"%.0f\" y=\"%.0f\">%s</text>\n",
               ox, oy, kPanel, kPanel, ox + 4, oy + 14, view.name);
  for (const auto& p : plot.map_points) {
    if (box.outside(p)) continue;
    const Eigen::Vector2d q = project(p);
    std::fprintf(f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"1.5\" fill=\"#888\"/>\n", q.x(), q.y());
  }
  std::vector<Eigen::Vector2d> pts;
  for (const auto& p : plot.ground_truth) pts.push_back(project(p));
  polyline(f, pts, "#2a8a2a", 2.0);
  pts.clear();
  for (const auto& p : plot.estimate) pts.push_back(project(p));
  polyline(f, pts, "#c02020", 1.2);
  // Scale bar: a round length near a fifth of the panel.
  const double target = 0.2 * kPanel / box.scale;
  const double bar = std::pow(10.0, std::floor(std::log10(target)));
  std::fprintf(f,
               "<line x1=\"%.0f\" y1=\"%.0f\" x2=\"%.1f\" y2=\"%.0f\" stroke=\"black\" "
               "stroke-width=\"2\"/>\n<text x=\"%.0f\" y=\"%.0f\">%g m</text>\n",
               ox + 10, oy + kPanel - 10, ox + 10 + bar * box.scale, oy + kPanel - 10, ox + 10,
               oy + kPanel - 16, bar);
}

}  // namespace

bool writeTrajectorySvg(const std::string& path, const TrajectoryPlot& plot, std::string* error) {
  const std::vector<Eigen::Vector3d>& ref =
      plot.ground_truth.size() >= 2 ? plot.ground_truth : plot.estimate;
  // Principal axes of the reference trajectory (ascending eigenvalues).
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : ref) mean += p;
  if (!ref.empty()) mean /= double(ref.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : ref) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  if (ref.size() >= 3 && eig.info() == Eigen::Success) axes = eig.eigenvectors();
  const View views[2] = {{axes.col(2), axes.col(1), "top view (along the least extent)"},
                         {axes.col(2), axes.col(0), "side view (along the middle extent)"}};

  // One scale for both panels: the largest extent of trajectories, with room.
  std::vector<const std::vector<Eigen::Vector3d>*> tracks = {&plot.estimate, &plot.ground_truth};
  double half = 1e-3;
  for (const auto* t : tracks)
    for (const auto& p : *t)
      for (int k = 0; k < 3; ++k) half = std::max(half, std::fabs(axes.col(k).dot(p - mean)));
  half *= 1.15;
  const Box box{mean, axes, half, (kPanel / 2) / half};
  int clipped = 0;
  for (const auto& p : plot.map_points) clipped += box.outside(p) ? 1 : 0;

  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) {
    *error = path + ": cannot write the file";
    return false;
  }
  const double width = 2 * kPanel + 3 * kMargin, height = kPanel + 2 * kMargin + 40;
  std::fprintf(f,
               "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
               "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%%\" "
               "height=\"100%%\" fill=\"white\"/>\n",
               width, height);
  std::fprintf(f, "<text x=\"%.0f\" y=\"18\" font-size=\"14\">", kMargin);
  for (char c : plot.title) {
    if (c == '<') std::fputs("&lt;", f);
    else if (c == '&') std::fputs("&amp;", f);
    else std::fputc(c, f);
  }
  std::fprintf(f, "</text>\n");
  for (int v = 0; v < 2; ++v)
    drawPanel(f, views[v], kMargin + v * (kPanel + kMargin), kMargin + 10, box, plot);
  std::fprintf(f,
               "<text x=\"%.0f\" y=\"%.0f\"><tspan fill=\"#c02020\">estimate</tspan>%s, "
               "<tspan fill=\"#888\">map points</tspan> (%zu, %d outside the view)</text>\n",
               kMargin, height - 14,
               plot.ground_truth.empty() ? "" : ", <tspan fill=\"#2a8a2a\">ground truth</tspan>",
               plot.map_points.size(), clipped);
  std::fprintf(f, "</svg>\n");
  const bool ok = std::fclose(f) == 0;
  if (!ok) *error = path + ": write error";
  return ok;
}

}  // namespace didslam::tool
