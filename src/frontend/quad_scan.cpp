// The dark quadrilaterals of a frame (quad_scan.hpp): thresholds by tiles,
// the outer contours of dark regions traced once each, those with four
// straight sides kept, each side fitted to sub-pixel edge points in
// undistorted coordinates, the corners the lines' intersections.
#include <didslam/quad_scan.hpp>

#include <cmath>

#include "bilinear_grey.hpp"

namespace didslam {

namespace {

// The four neighbours, clockwise on screen (x right, y down) from east.
constexpr int kDx4[4] = {1, 0, -1, 0};
constexpr int kDy4[4] = {0, 1, 0, -1};

}  // namespace

template <typename S>
Status QuadScan<S>::init(const CameraModel<S>& camera, const QuadScanParams& params) {
  if (!camera.valid() || params.min_side_px < 20 || params.min_side_px > BasicConfig<S>::kMaxImageWidth ||
      params.min_contrast < 10 || params.min_contrast > 255 || !(params.max_edge_rms_px > 0.0f) ||
      !(params.edge_reach >= 0.05f && params.edge_reach <= 0.45f) ||
      !std::isfinite(params.max_edge_rms_px) || params.max_trace_steps < 1000 || params.dark_percent < 10 ||
      params.dark_percent > 90)
    return Status::kInvalidArgument;
  camera_ = camera;
  params_ = params;
  initialised_ = true;
  image_ = GreyImageView{};
  return Status::kOk;
}

template <typename S>
Status QuadScan<S>::start(const GreyImageView& image) {
  stats_ = QuadScanStats{};
  image_ = GreyImageView{};
  if (!initialised_) return Status::kBadState;
  if (!image.valid() || image.width != camera_.intrinsics().width ||
      image.height != camera_.intrinsics().height || image.width > BasicConfig<S>::kMaxImageWidth ||
      image.height > BasicConfig<S>::kMaxImageHeight)
    return Status::kBadData;
  computeThresholds(image);
  image_ = image;
  budget_ = params_.max_trace_steps;
  next_x_ = 0;
  next_y_ = 0;
  return Status::kOk;
}

template <typename S>
Status QuadScan<S>::next(Quad<S>* quad) {
  if (!image_.valid()) return Status::kBadState;
  const GreyImageView& image = image_;
  for (int y = next_y_; y < image.height; ++y) {
    // The row and the one above it with their tiles' thresholds: the start
    // test runs on every pixel, so it reads them directly.
    const std::uint8_t* row = image.row(y);
    const std::uint8_t* above = y > 0 ? image.row(y - 1) : nullptr;
    const std::uint8_t* t_row = threshold_ + (y / kTile_px) * tiles_x_;
    const std::uint8_t* t_above = y > 0 ? threshold_ + ((y - 1) / kTile_px) * tiles_x_ : nullptr;
    for (int x = y == next_y_ ? next_x_ : 0; x < image.width; ++x) {
      if (row[x] >= t_row[x / kTile_px]) continue;  // light
      if (x > 0 && row[x - 1] < t_row[(x - 1) / kTile_px]) continue;  // west dark: not a top
      if (above != nullptr && above[x] < t_above[x / kTile_px]) continue;   // north dark
      if (!deepBelow(image, x, y)) continue;
      const int n = trace(image, x, y, &budget_);
      if (n < 0) {
        image_ = GreyImageView{};
        return Status::kBudgetExhausted;
      }
      if (n == 0) continue;
      ++stats_.contours_traced;
      int corner_index[4];
      if (!fitQuad(n, corner_index)) continue;
      ++stats_.quads;
      if (!refine(image, corner_index, quad)) continue;
      ++stats_.refined;
      next_y_ = y;
      next_x_ = x + 1;
      return Status::kOk;
    }
  }
  image_ = GreyImageView{};
  return Status::kNotFound;
}

// Each tile's threshold lies dark_percent of the way from the darkest to
// the brightest pixel of its 3x3 tiles (48 px square), where they differ by
// min_contrast: at 50 the level halfway between a marker's black and its
// white, whatever the lighting. A tile without contrast (inside the black
// square, or a blank wall) takes the mean of the others' thresholds
// instead, which puts the marker's black below it and its white above.
template <typename S>
void QuadScan<S>::computeThresholds(const GreyImageView& image) {
  tiles_x_ = (image.width + kTile_px - 1) / kTile_px;
  tiles_y_ = (image.height + kTile_px - 1) / kTile_px;
  for (int ty = 0; ty < tiles_y_; ++ty) {
    for (int tx = 0; tx < tiles_x_; ++tx) {
      int lo = 255, hi = 0;
      const int x1 = tx * kTile_px + kTile_px < image.width ? tx * kTile_px + kTile_px : image.width;
      const int y1 = ty * kTile_px + kTile_px < image.height ? ty * kTile_px + kTile_px : image.height;
      for (int y = ty * kTile_px; y < y1; ++y) {
        const std::uint8_t* row = image.row(y);
        for (int x = tx * kTile_px; x < x1; ++x) {
          lo = row[x] < lo ? row[x] : lo;
          hi = row[x] > hi ? row[x] : hi;
        }
      }
      tile_min_[ty * tiles_x_ + tx] = static_cast<std::uint8_t>(lo);
      tile_max_[ty * tiles_x_ + tx] = static_cast<std::uint8_t>(hi);
    }
  }
  long sum = 0;
  int count = 0;
  for (int ty = 0; ty < tiles_y_; ++ty) {
    for (int tx = 0; tx < tiles_x_; ++tx) {
      int lo = 255, hi = 0;
      for (int j = ty - 1; j <= ty + 1; ++j) {
        for (int i = tx - 1; i <= tx + 1; ++i) {
          if (i < 0 || j < 0 || i >= tiles_x_ || j >= tiles_y_) continue;
          lo = tile_min_[j * tiles_x_ + i] < lo ? tile_min_[j * tiles_x_ + i] : lo;
          hi = tile_max_[j * tiles_x_ + i] > hi ? tile_max_[j * tiles_x_ + i] : hi;
        }
      }
      // 0 marks a tile without contrast (no threshold is 0: hi - lo >= 10).
      std::uint8_t t = 0;
      if (hi - lo >= params_.min_contrast) {
        t = static_cast<std::uint8_t>(lo + ((hi - lo) * params_.dark_percent + 50) / 100);
        sum += t;
        ++count;
      }
      threshold_[ty * tiles_x_ + tx] = t;
    }
  }
  const std::uint8_t fallback = static_cast<std::uint8_t>(count > 0 ? (sum + count / 2) / count : 128);
  for (int k = 0; k < tiles_x_ * tiles_y_; ++k)
    if (threshold_[k] == 0) threshold_[k] = fallback;
}

template <typename S>
bool QuadScan<S>::dark(const GreyImageView& image, int x, int y) const {
  // One unsigned comparison per axis also refuses negative coordinates.
  if (unsigned(x) >= unsigned(image.width) || unsigned(y) >= unsigned(image.height)) return false;
  return image.data[y * image.stride + x] < threshold_[(unsigned(y) / kTile_px) * tiles_x_ + unsigned(x) / kTile_px];
}

template <typename S>
bool QuadScan<S>::deepBelow(const GreyImageView& image, int x, int y) const {
  // From the top of a region, a square reaches at least a border's width
  // (a fifth of its side) straight down or along one of the diagonals below
  // (its corner's angle, under any view, spans one of them); the small blobs
  // of a texture do not, and are not traced.
  const int depth = params_.min_side_px / 5;
  for (int dx = -1; dx <= 1; ++dx) {
    int k = 1;
    while (k <= depth && dark(image, x + dx * k, y + k)) ++k;
    if (k > depth) return true;
  }
  return false;
}

// The outer contour of the 4-connected dark region whose pixel (x0, y0) has
// light west and north neighbours, clockwise on screen with the region on
// the right, by following its edge: from each pixel the first dark
// neighbour of left, straight on, right and back. 4-connected, so that two
// squares touching only at a corner (a checkerboard's) are two regions.
// Only the trace that starts at the region's first pixel in raster order is
// kept, so each contour is traced to its end once; a trace that meets an
// earlier pixel stops there. Returns the points stored, 0 for a trace
// abandoned (not first, longer than kMaxContourPoints, or meandering), -1
// when the budget ran out.
template <typename S>
int QuadScan<S>::trace(const GreyImageView& image, int x0, int y0, int* budget) {
  int n = 0;
  contour_[n++] = Point16{static_cast<std::int16_t>(x0), static_cast<std::int16_t>(y0)};
  int x = x0, y = y0;
  int heading = 3;  // as if arrived going north: west and north are light
  int first_dir = -1;
  int x_min = x0, x_max = x0, y_max = y0;  // the points' bounding box (y0 is its top)
  for (;;) {
    if (--*budget < 0) return -1;
    ++stats_.trace_steps;
    int dir = -1;
    for (int k = 0; k < 4; ++k) {
      const int d = (heading + 3 + k) & 3;  // left, straight, right, back
      if (dark(image, x + kDx4[d], y + kDy4[d])) {
        dir = d;
        break;
      }
    }
    if (dir < 0) return n;  // a single pixel
    if (x == x0 && y == y0) {
      if (first_dir < 0) {
        first_dir = dir;
      } else if (dir == first_dir) {
        return n;  // the same state again: closed (Jacob's criterion)
      }
    }
    x += kDx4[dir];
    y += kDy4[dir];
    heading = dir;
    if (y < y0 || (y == y0 && x < x0)) return 0;
    if (x == x0 && y == y0) continue;
    if (n == kMaxContourPoints) return 0;
    // A convex outline takes |dx| + |dy| steps per side, its bounding box's
    // perimeter in all (threshold jags add a few): a trace far longer
    // meanders (texture) and is no quad.
    x_min = x < x_min ? x : x_min;
    x_max = x > x_max ? x : x_max;
    y_max = y > y_max ? y : y_max;
    if (n > 3 * ((x_max - x_min) + (y_max - y0)) + 32) return 0;
    contour_[n++] = Point16{static_cast<std::int16_t>(x), static_cast<std::int16_t>(y)};
  }
}

// Four corners of the contour (indices in trace order) when it is a convex
// quadrilateral: the point farthest from the centroid, the point farthest
// from it, and on each arc between them the point farthest from their
// chord; every point within 1.5 px + 6 % of its side from its side's chord
// (the lens may bend a long edge by a few pixels; an occluder's notch or a
// cut corner is deeper).
template <typename S>
bool QuadScan<S>::fitQuad(int n, int corner_index[4]) const {
  if (n < (params_.min_side_px * 28) / 10) return false;  // 4 sides (4-connected: at least a side's length each)
  double cx = 0.0, cy = 0.0;
  for (int i = 0; i < n; ++i) {
    cx += contour_[i].x;
    cy += contour_[i].y;
  }
  cx /= n;
  cy /= n;
  auto far_from = [&](double px, double py) {
    int best = 0;
    double best_d2 = -1.0;
    for (int i = 0; i < n; ++i) {
      const double d2 = (contour_[i].x - px) * (contour_[i].x - px) + (contour_[i].y - py) * (contour_[i].y - py);
      if (d2 > best_d2) {
        best_d2 = d2;
        best = i;
      }
    }
    return best;
  };
  const int a = far_from(cx, cy);
  const int b = far_from(contour_[a].x, contour_[a].y);
  // Signed distance from the chord a->b, on each arc.
  const double ux = contour_[b].x - contour_[a].x, uy = contour_[b].y - contour_[a].y;
  const double ulen = std::sqrt(ux * ux + uy * uy);
  if (ulen < params_.min_side_px) return false;
  int c1 = -1, c3 = -1;
  double d1 = 0.0, d3 = 0.0;
  for (int k = 1; k < n; ++k) {
    const int i = (a + k) % n;
    const double s = (ux * (contour_[i].y - contour_[a].y) - uy * (contour_[i].x - contour_[a].x)) / ulen;
    const bool first_arc = ((i - a + n) % n) < ((b - a + n) % n);
    if (first_arc && std::fabs(s) > d1) {
      d1 = std::fabs(s);
      c1 = i;
    } else if (!first_arc && std::fabs(s) > d3) {
      d3 = std::fabs(s);
      c3 = i;
    }
  }
  if (c1 < 0 || c3 < 0) return false;
  corner_index[0] = a;
  corner_index[1] = c1;
  corner_index[2] = b;
  corner_index[3] = c3;
  // Convex, turning the same way at every corner, and each arc straight.
  for (int k = 0; k < 4; ++k) {
    const Point16 p = contour_[corner_index[k]], q = contour_[corner_index[(k + 1) % 4]];
    const Point16 r = contour_[corner_index[(k + 2) % 4]];
    const double cross = double(q.x - p.x) * (r.y - q.y) - double(q.y - p.y) * (r.x - q.x);
    if (cross <= 0.0) return false;  // clockwise on screen (y down) turns positive
    const double ex = q.x - p.x, ey = q.y - p.y;
    const double len = std::sqrt(ex * ex + ey * ey);
    if (len < 0.8 * params_.min_side_px) return false;
    const double tolerance = 1.5 + 0.06 * len;
    for (int i = corner_index[k]; i != corner_index[(k + 1) % 4]; i = (i + 1) % n) {
      const double dist = std::fabs(ex * (contour_[i].y - p.y) - ey * (contour_[i].x - p.x)) / len;
      if (dist > tolerance) return false;
    }
  }
  return true;
}

// Each side as a line in normalised undistorted coordinates, fitted (total
// least squares, one refit without the points beyond 3 RMS) to sub-pixel
// edge points: along the side's normal, the step located by the area under
// the grey-level profile about its steepest rise. The lens bends straight
// edges in the image, not in undistorted coordinates, so the corners are
// the lines' intersections there, distorted back to pixels.
template <typename S>
bool QuadScan<S>::refine(const GreyImageView& image, const int corner_index[4],
                                     Quad<S>* d) const {
  // Samples along the normal: 0.25 px apart across a short reach, 0.5 px
  // across a long one (measured: the marker's corners within 0.01 px of the
  // finer sampling's, the board's search at 70 % of the cost).
  constexpr int kMaxProfileSteps = 41;
  constexpr float kLongReach_px = 5.0f;
  const S f = camera_.intrinsics().fx;
  Vec3<S> line[4];
  double sum_sq = 0.0;
  int fitted = 0;
  float contrast_sum = 0.0f;
  int contrast_count = 0;
  for (int k = 0; k < 4; ++k) {
    const Point16 p = contour_[corner_index[k]], q = contour_[corner_index[(k + 1) % 4]];
    const float ex = float(q.x - p.x), ey = float(q.y - p.y);
    const float len = std::sqrt(ex * ex + ey * ey);
    const float tx = ex / len, ty = ey / len;
    const float nx = ty, ny = -tx;  // outward: the dark region is on the right of the trace
    // Search edge_reach of the side each way (the marker: not as far as its
    // code, nor past its margin). The area's window is what the search
    // leaves room for about a peak near its middle: 3 px each side on a
    // large square, less on the smallest.
    const float reach = params_.edge_reach * len < 10.0f ? params_.edge_reach * len : 10.0f;
    const float step = reach > kLongReach_px ? 0.5f : 0.25f;
    const int steps = 1 + static_cast<int>(2.0f * reach / step);
    // The area is taken up to 3 px each side of the peak, in what the guards
    // of 2 samples and 1.5 px for the peak's place leave.
    const int half_room = (steps - 1) / 2 - 2 - static_cast<int>(1.5f / step);
    const int window = static_cast<int>(3.0f / step);
    const int half = half_room < window ? half_room : window;
    if (half < 4) return false;
    Vec2<S> xn[kEdgeSamples];
    int m = 0;
    for (int j = 0; j < kEdgeSamples; ++j) {
      const float frac = 0.12f + 0.76f * (float(j) + 0.5f) / float(kEdgeSamples);
      // The contour runs along the dark pixels' centres, half a pixel inside.
      const float bx = float(p.x) + frac * ex + 0.5f * nx, by = float(p.y) + frac * ey + 0.5f * ny;
      float profile[kMaxProfileSteps];
      bool inside = true;
      for (int s = 0; s < steps && inside; ++s) {
        const float o = -reach + step * float(s);
        inside = detail::bilinear(image, bx + o * nx, by + o * ny, &profile[s]);
      }
      if (!inside) continue;
      const float rise = profile[steps - 1] - profile[0];
      if (rise < 0.5f * float(params_.min_contrast)) continue;
      int best = 1;
      float best_g = -1.0f;
      for (int s = 1; s + 1 < steps; ++s) {
        const float g = profile[s + 1] - profile[s - 1];
        if (g > best_g) {
          best_g = g;
          best = s;
        }
      }
      // The step's position from the area under the profile about the peak
      // (the centroid of its derivative): exact for any symmetric blur, and,
      // unlike the peak itself, not pulled towards the pixel grid when the
      // edge is sharper than the sampling.
      const int lo = best - half, hi = best + half;
      if (lo < 2 || hi + 2 >= steps) continue;
      const float dark_level = (profile[lo - 2] + profile[lo - 1] + profile[lo]) / 3.0f;
      const float light_level = (profile[hi] + profile[hi + 1] + profile[hi + 2]) / 3.0f;
      if (light_level - dark_level < 0.5f * float(params_.min_contrast)) continue;
      float area = 0.0f;  // in samples x grey levels
      for (int s = lo; s < hi; ++s) area += 0.5f * (profile[s] + profile[s + 1]) - dark_level;
      const float edge = float(hi) - area / (light_level - dark_level);
      if (!(edge > float(lo) && edge < float(hi))) continue;
      const float o = -reach + step * edge;
      const Vec2<S> uv(S(bx + o * nx), S(by + o * ny));
      if (camera_.unproject(uv, xn[m], nullptr) != Status::kOk) continue;
      contrast_sum += rise;
      ++contrast_count;
      ++m;
    }
    if (m < kEdgeSamples / 2) return false;
    // Total least squares, then once more without the points beyond 3 RMS
    // (or 0.5 px): noise or a stray gradient can pull a profile's peak.
    bool keep[kEdgeSamples];
    for (int j = 0; j < m; ++j) keep[j] = true;
    Vec2<S> normal = Vec2<S>::Zero();
    S offset_line = S(0);
    for (int pass = 0; pass < 2; ++pass) {
      Vec2<S> mean = Vec2<S>::Zero();
      int used = 0;
      for (int j = 0; j < m; ++j)
        if (keep[j]) {
          mean += xn[j];
          ++used;
        }
      if (used < kEdgeSamples / 2) return false;
      mean /= S(used);
      S sxx = S(0), sxy = S(0), syy = S(0);
      for (int j = 0; j < m; ++j)
        if (keep[j]) {
          const Vec2<S> e = xn[j] - mean;
          sxx += e.x() * e.x();
          sxy += e.x() * e.y();
          syy += e.y() * e.y();
        }
      // The smaller eigenvalue's eigenvector of [sxx sxy; sxy syy] is the normal.
      // lambda_min as det / lambda_max: the difference of two nearly equal
      // numbers loses float's digits when the points lie close to a line.
      const S half_trace = S(0.5) * (sxx + syy);
      const S root = std::sqrt(S(0.25) * (sxx - syy) * (sxx - syy) + sxy * sxy);
      const S lambda_max = half_trace + root;
      if (!(lambda_max > S(0))) return false;
      const S lambda_min = (sxx * syy - sxy * sxy) / lambda_max;
      Vec2<S> nrm = std::fabs(sxx - lambda_min) > std::fabs(syy - lambda_min)
                        ? Vec2<S>(-sxy, sxx - lambda_min)
                        : Vec2<S>(syy - lambda_min, -sxy);
      const S nn = nrm.norm();
      if (!(nn > S(0))) return false;
      normal = nrm / nn;
      offset_line = normal.dot(mean);
      const S rms = std::sqrt(lambda_min > S(0) ? lambda_min / S(used) : S(0));
      if (pass == 0) {
        const S cut = std::fmax(S(3) * rms, S(0.5) / f);
        for (int j = 0; j < m; ++j) keep[j] = std::fabs(normal.dot(xn[j]) - offset_line) <= cut;
      } else {
        sum_sq += double(lambda_min > S(0) ? lambda_min : S(0)) * double(f) * double(f);
        fitted += used;
      }
    }
    line[k] = Vec3<S>(normal.x(), normal.y(), -offset_line);
  }
  d->edge_rms_px = static_cast<float>(std::sqrt(sum_sq / double(fitted)));
  d->contrast = contrast_sum / float(contrast_count);
  if (!(d->edge_rms_px <= params_.max_edge_rms_px)) return false;
  // Corner k lies on the sides k-1 (into it) and k (out of it).
  float shortest = 1e30f;
  for (int k = 0; k < 4; ++k) {
    const Vec3<S>& l0 = line[(k + 3) % 4];
    const Vec3<S>& l1 = line[k];
    const Vec3<S> X(l0.y() * l1.z() - l0.z() * l1.y(), l0.z() * l1.x() - l0.x() * l1.z(),
                    l0.x() * l1.y() - l0.y() * l1.x());  // the lines' meet, homogeneous
    if (!(std::fabs(X.z()) > S(1e-12))) return false;
    if (camera_.project(Vec3<S>(X.x() / X.z(), X.y() / X.z(), S(1)), d->corner_uv[k], nullptr) != Status::kOk)
      return false;
    // The refined corner must be near the contour's: within a few pixels
    // and a fifth of the longer side meeting there (the contour cuts
    // corners that blur rounds, and more so where a lowered threshold
    // parts squares that touch at their corners).
    const Point16 c = contour_[corner_index[k]];
    const Point16 before = contour_[corner_index[(k + 3) % 4]], after = contour_[corner_index[(k + 1) % 4]];
    const float side_in = std::hypot(float(c.x - before.x), float(c.y - before.y));
    const float side_out = std::hypot(float(after.x - c.x), float(after.y - c.y));
    const Vec2<S> delta = d->corner_uv[k] - Vec2<S>(S(c.x), S(c.y));
    if (!(delta.norm() < S(3) + S(0.2f * (side_in > side_out ? side_in : side_out)))) return false;
  }
  for (int k = 0; k < 4; ++k) {
    const float side = static_cast<float>((d->corner_uv[(k + 1) % 4] - d->corner_uv[k]).norm());
    shortest = side < shortest ? side : shortest;
  }
  d->side_px = shortest;
  return shortest >= float(params_.min_side_px);
}

template class QuadScan<float>;
template class QuadScan<double>;

}  // namespace didslam
