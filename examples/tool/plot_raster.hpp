// A small raster plotter for the tool's PNG figures: a canvas of palette
// indices, lines, filled rectangles, text in a built-in 5x9 font, and plot
// panels with ticked, labelled axes in data units.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "png_writer.hpp"

namespace didslam::tool {

/// The palette of the figures (indices into Canvas::image.palette).
enum Colour : std::uint8_t {
  kWhite, kBlack, kGrey, kLightGrey, kBlue, kRed, kGreen, kOrange, kShade, kColourCount
};

class Canvas {
 public:
  Canvas(int width, int height);

  int width() const { return image_.width; }
  int height() const { return image_.height; }
  const IndexedImage& image() const { return image_; }

  void set(int x, int y, std::uint8_t c);  ///< outside the canvas: ignored
  void fillRect(int x0, int y0, int x1, int y1, std::uint8_t c);  ///< inclusive corners
  /// A line `thickness` pixels wide (Bresenham, a square pen).
  void line(double x0, double y0, double x1, double y1, std::uint8_t c, int thickness = 1);
  /// Text with its top-left corner at (x, y), each font pixel scale × scale;
  /// upper case is drawn as lower case, unknown characters as blanks.
  void text(int x, int y, const std::string& s, std::uint8_t c, int scale = 2);
  static int textWidth(const std::string& s, int scale = 2) { return int(s.size()) * 6 * scale; }

 private:
  IndexedImage image_;
};

/// A rectangle of the canvas mapping data (x, y) to pixels, y upwards.
struct Panel {
  int left = 0, top = 0, right = 0, bottom = 0;  ///< pixel frame of the plot area
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;

  double px(double x) const { return left + (x - x_min) / (x_max - x_min) * (right - left); }
  double py(double y) const { return bottom - (y - y_min) / (y_max - y_min) * (bottom - top); }
  /// Widens the smaller data range so one unit is as long on both axes.
  void equalAspect();
  /// Frame, grid, ticks with numbers, and the axis labels.
  void drawAxes(Canvas* canvas, const std::string& x_label, const std::string& y_label) const;
  /// A polyline of data points, clipped to the panel.
  void polyline(Canvas* canvas, const std::vector<double>& xs, const std::vector<double>& ys,
                std::uint8_t c, int thickness = 2) const;
};

/// Tick positions over [lo, hi] at a step of 1, 2 or 5 × 10^k, about n of them.
std::vector<double> niceTicks(double lo, double hi, int n, double* step);

}  // namespace didslam::tool
