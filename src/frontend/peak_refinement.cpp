// Sub-pixel peak refinement by a quadratic fit over the 3x3 neighbourhood.
#include "frontend/peak_refinement.hpp"

#include <didslam/zncc.hpp>

#include "frontend/zncc_kernel.hpp"

namespace didslam::frontend::detail {

namespace {

// The integer peak is the best pixel, so the true maximum lies within half
// a pixel of it; a fit that says otherwise is extrapolating.
float clampHalf(float v) { return v < -0.5f ? -0.5f : (v > 0.5f ? 0.5f : v); }

bool present(float v) { return v > kZnccNoScore; }

// Vertex of the parabola through (-1, m), (0, c), (1, p); 0 when it does not
// curve down (a plateau or a saddle gives no better estimate than the peak).
float parabolaVertex(float m, float c, float p) {
  const float curvature = m - 2.0f * c + p;
  if (!(curvature < 0.0f)) return 0.0f;
  return clampHalf(0.5f * (m - p) / curvature);
}

}  // namespace

void refinePeak(const float s[3][3], float& dx, float& dy) {
  dx = 0.0f;
  dy = 0.0f;
  bool all = true;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) all = all && present(s[j][i]);
  if (all) {
    // s ≈ s0 + b x + c y + d x² + e xy + f y², interpolating the centre
    // row and column exactly and taking the cross term from the four
    // diagonals. (A least-squares fit over all nine points was tried first:
    // a correlation peak is closer to a cone than a paraboloid along the
    // diagonals, and the corners biased it by up to 0.2 px at an exact
    // integer shift; this form stays within a few hundredths there.)
    const float b = 0.5f * (s[1][2] - s[1][0]);
    const float c = 0.5f * (s[2][1] - s[0][1]);
    const float d = 0.5f * (s[1][2] + s[1][0]) - s[1][1];
    const float f = 0.5f * (s[2][1] + s[0][1]) - s[1][1];
    const float e = 0.25f * (s[2][2] - s[2][0] - s[0][2] + s[0][0]);
    // Stationary point: [2d e; e 2f] (dx, dy) = −(b, c); a maximum needs the
    // Hessian negative definite.
    const float det = 4.0f * d * f - e * e;
    if (d < 0.0f && det > 0.0f) {
      dx = clampHalf(-(2.0f * f * b - e * c) / det);
      dy = clampHalf(-(2.0f * d * c - e * b) / det);
      return;
    }
  }
  if (present(s[1][0]) && present(s[1][2])) dx = parabolaVertex(s[1][0], s[1][1], s[1][2]);
  if (present(s[0][1]) && present(s[2][1])) dy = parabolaVertex(s[0][1], s[1][1], s[2][1]);
}

void refinePeakAt(const Patch& patch, const GreyImageView& image, int x, int y, float peakScore,
                  float& dx, float& dy) {
  // Each neighbour row is one blocked run of up to three windows (cheaper
  // than three single windows); the run is cut to where windows fit.
  float s[3][3];
  const int xMin = Patch::kHalf;
  const int xMax = image.width - 1 - Patch::kHalf;
  const int yMin = Patch::kHalf;
  const int yMax = image.height - 1 - Patch::kHalf;
  const int xs = x - 1 < xMin ? xMin : x - 1;
  const int xe = x + 1 > xMax ? xMax : x + 1;
  for (int j = -1; j <= 1; ++j) {
    for (int i = 0; i < 3; ++i) s[j + 1][i] = kZnccNoScore;
    const int yy = y + j;
    if (yy < yMin || yy > yMax) continue;
    float run[3];
    scoreRun(patch, image, yy, xs, xe, run);
    for (int xx = xs; xx <= xe; ++xx) s[j + 1][xx - x + 1] = run[xx - xs];
  }
  s[1][1] = peakScore;  // recomputed above with the same sums: the same value
  refinePeak(s, dx, dy);
}

}  // namespace didslam::frontend::detail
