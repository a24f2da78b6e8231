// The raster plotter of the tool's figures (plot_raster.hpp).
#include "plot_raster.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace didslam::tool {

namespace {

// The built-in font: 5 columns x 9 rows a glyph (7 above the baseline, 2 for
// descenders), '#' set, drawn for this tool (digits, lower case, and the
// signs axis labels use).
struct Glyph {
  char c;
  const char* rows;  // 45 characters, row by row
};
const Glyph kFont[] = {
    {'0', ".###.#...##..###.#.###..##...#.###..........."},
    {'1', "..#...##....#....#....#....#...###..........."},
    {'2', ".###.#...#....#...#...#...#...#####.........."},
    {'3', "#####...#...#.....#.....##...#.###..........."},
    {'4', "...#...##..#.#.#..#.#####...#....#..........."},
    {'5', "######....####.....#....##...#.###..........."},
    {'6', "..##..#...#....####.#...##...#.###..........."},
    {'7', "#####....#...#...#...#....#....#............."},
    {'8', ".###.#...##...#.###.#...##...#.###..........."},
    {'9', ".###.#...##...#.####....#...#..##............"},
    {'.', "..........................##...##............"},
    {'-', "................###.........................."},
    {'+', ".......#....#..#####..#....#................."},
    {'[', ".###..#....#....#....#....#....###..........."},
    {']', ".###....#....#....#....#....#..###..........."},
    {'(', "...#...#...#....#....#.....#.....#..........."},
    {')', ".#.....#.....#....#....#...#...#............."},
    {'/', ".........#...#...#...#...#..................."},
    {':', "......##...##........##...##................."},
    {',', "..........................##...##....#...#..."},
    {'_', "...................................#####....."},
    {'%', "##...##..#...#...#...#...#..##...##.........."},
    {'=', "..........#####.....#####...................."},
    {'a', "...........###.....#.#####...#.####.........."},
    {'b', "#....#....#.##.##..##...##...#####..........."},
    {'c', "...........###.#....#....#...#.###..........."},
    {'d', "....#....#.##.##..###...##...#.####.........."},
    {'e', "...........###.#...#######.....###..........."},
    {'f', "..##..#..#.#...###...#....#....#............."},
    {'g', "...........#####...##...##...#.####....#.###."},
    {'h', "#....#....#.##.##..##...##...##...#.........."},
    {'i', "..#........##....#....#....#...###..........."},
    {'j', "...#........##....#....#....#....#.#..#..##.."},
    {'k', "#....#....#..#.#.#..##...#.#..#..#..........."},
    {'l', ".##....#....#....#....#....#...###..........."},
    {'m', "..........##.#.#.#.##.#.##...##...#.........."},
    {'n', "..........#.##.##..##...##...##...#.........."},
    {'o', "...........###.#...##...##...#.###..........."},
    {'p', "..........####.#...##...##...#####.#....#...."},
    {'q', "...........#####...##...##...#.####....#....#"},
    {'r', "..........#.##.##..##....#....#.............."},
    {'s', "...........###.#.....###.....#####..........."},
    {'t', ".#....#...###...#....#....#..#..##..........."},
    {'u', "..........#...##...##...##..##.##.#.........."},
    {'v', "..........#...##...##...#.#.#...#............"},
    {'w', "..........#...##...##.#.##.#.#.#.#..........."},
    {'x', "..........#...#.#.#...#...#.#.#...#.........."},
    {'y', "..........#...##...##...##...#.####....#.###."},
    {'z', "..........#####...#...#...#...#####.........."},
};

const char* glyphRows(char c) {
  if (c >= 'A' && c <= 'Z') c = char(c - 'A' + 'a');
  for (const Glyph& g : kFont)
    if (g.c == c) return g.rows;
  return nullptr;
}

}  // namespace

Canvas::Canvas(int width, int height) {
  image_.width = width;
  image_.height = height;
  image_.pixels.assign(std::size_t(width) * std::size_t(height), kWhite);
  image_.palette = {{255, 255, 255}, {0, 0, 0},     {128, 128, 128}, {225, 225, 225}, {30, 90, 200},
                    {215, 40, 40},   {30, 150, 60}, {240, 150, 20},  {255, 222, 170}};
}

void Canvas::set(int x, int y, std::uint8_t c) {
  if (x < 0 || y < 0 || x >= image_.width || y >= image_.height) return;
  image_.pixels[std::size_t(y) * std::size_t(image_.width) + std::size_t(x)] = c;
}

void Canvas::fillRect(int x0, int y0, int x1, int y1, std::uint8_t c) {
  if (x0 > x1) std::swap(x0, x1);
  if (y0 > y1) std::swap(y0, y1);
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) set(x, y, c);
}

void Canvas::line(double fx0, double fy0, double fx1, double fy1, std::uint8_t c, int thickness) {
  if (!std::isfinite(fx0) || !std::isfinite(fy0) || !std::isfinite(fx1) || !std::isfinite(fy1))
    return;
  int x0 = int(std::lround(fx0)), y0 = int(std::lround(fy0));
  const int x1 = int(std::lround(fx1)), y1 = int(std::lround(fy1));
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  const int lo = -(thickness - 1) / 2, hi = thickness / 2;
  int err = dx + dy;
  for (;;) {
    fillRect(x0 + lo, y0 + lo, x0 + hi, y0 + hi, c);
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
}

void Canvas::text(int x, int y, const std::string& s, std::uint8_t c, int scale) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char* rows = glyphRows(s[i]);
    if (!rows) continue;
    const int gx = x + int(i) * 6 * scale;
    for (int r = 0; r < 9; ++r)
      for (int col = 0; col < 5; ++col)
        if (rows[r * 5 + col] == '#')
          fillRect(gx + col * scale, y + r * scale, gx + col * scale + scale - 1,
                   y + r * scale + scale - 1, c);
  }
}

std::vector<double> niceTicks(double lo, double hi, int n, double* step) {
  std::vector<double> ticks;
  const double range = hi - lo;
  if (!(range > 0) || !std::isfinite(range) || n < 1) {
    *step = 1;
    return ticks;
  }
  const double raw = range / n;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  *step = (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * mag;
  for (double t = std::ceil(lo / *step - 1e-9) * *step; t <= hi + 1e-9 * range; t += *step)
    ticks.push_back(std::fabs(t) < 1e-12 * range ? 0.0 : t);
  return ticks;
}

void Panel::equalAspect() {
  const double w = right - left, h = bottom - top;
  const double sx = (x_max - x_min) / w, sy = (y_max - y_min) / h;  // units per pixel
  if (sx > sy) {
    const double mid = 0.5 * (y_min + y_max), half = 0.5 * sx * h;
    y_min = mid - half;
    y_max = mid + half;
  } else {
    const double mid = 0.5 * (x_min + x_max), half = 0.5 * sy * w;
    x_min = mid - half;
    x_max = mid + half;
  }
}

void Panel::drawAxes(Canvas* canvas, const std::string& x_label, const std::string& y_label) const {
  auto label = [](double v, double step) {
    const int decimals = std::max(0, int(std::ceil(-std::log10(step) - 1e-9)));
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return std::string(buf);
  };
  double step = 1;
  for (double t : niceTicks(x_min, x_max, 6, &step)) {
    const int x = int(std::lround(px(t)));
    canvas->line(x, top, x, bottom, kLightGrey);
    canvas->line(x, bottom, x, bottom + 6, kBlack);
    const std::string s = label(t, step);
    canvas->text(x - Canvas::textWidth(s) / 2, bottom + 10, s, kBlack);
  }
  for (double t : niceTicks(y_min, y_max, 5, &step)) {
    const int y = int(std::lround(py(t)));
    canvas->line(left, y, right, y, kLightGrey);
    canvas->line(left - 6, y, left, y, kBlack);
    const std::string s = label(t, step);
    canvas->text(left - 10 - Canvas::textWidth(s), y - 7, s, kBlack);
  }
  canvas->line(left, top, right, top, kBlack);
  canvas->line(left, bottom, right, bottom, kBlack);
  canvas->line(left, top, left, bottom, kBlack);
  canvas->line(right, top, right, bottom, kBlack);
  canvas->text((left + right - Canvas::textWidth(x_label)) / 2, bottom + 32, x_label, kBlack);
  canvas->text(left, top - 22, y_label, kBlack);
}

void Panel::polyline(Canvas* canvas, const std::vector<double>& xs, const std::vector<double>& ys,
                     std::uint8_t c, int thickness) const {
  auto inside = [&](double x, double y) {
    return x >= std::min(x_min, x_max) && x <= std::max(x_min, x_max) &&
           y >= std::min(y_min, y_max) && y <= std::max(y_min, y_max);
  };
  const std::size_t n = std::min(xs.size(), ys.size());
  for (std::size_t i = 1; i < n; ++i)
    if (inside(xs[i - 1], ys[i - 1]) && inside(xs[i], ys[i]))
      canvas->line(px(xs[i - 1]), py(ys[i - 1]), px(xs[i]), py(ys[i]), c, thickness);
}

}  // namespace didslam::tool
