// The start marker's detector (square_marker.hpp): of the frame's dark
// quadrilaterals (quad_scan.hpp), the one whose code reads as the marker's,
// its corners named by the code.
#include <didslam/square_marker.hpp>

#include <cmath>

#include "bilinear_grey.hpp"

namespace didslam {

namespace {

// A point of the unit marker (u right, v down, the black square [0, 1]²)
// through the square-to-quad homography (Heckbert 1989, §2.2.3) onto the
// corners X[0..3] (normalised undistorted coordinates) of (0,0), (1,0),
// (1,1), (0,1).
template <typename S>
struct UnitToQuad {
  S a, b, c, d, e, f, g, h;
  bool valid;  ///< false for corners three of which are in line
  explicit UnitToQuad(const Vec2<S> X[4]) {
    const S sx = X[0].x() - X[1].x() + X[2].x() - X[3].x();
    const S sy = X[0].y() - X[1].y() + X[2].y() - X[3].y();
    const S dx1 = X[1].x() - X[2].x(), dx2 = X[3].x() - X[2].x();
    const S dy1 = X[1].y() - X[2].y(), dy2 = X[3].y() - X[2].y();
    const S den = dx1 * dy2 - dx2 * dy1;
    valid = den != S(0);
    g = valid ? (sx * dy2 - dx2 * sy) / den : S(0);
    h = valid ? (dx1 * sy - sx * dy1) / den : S(0);
    a = X[1].x() - X[0].x() + g * X[1].x();
    b = X[3].x() - X[0].x() + h * X[3].x();
    c = X[0].x();
    d = X[1].y() - X[0].y() + g * X[1].y();
    e = X[3].y() - X[0].y() + h * X[3].y();
    f = X[0].y();
  }
  Vec2<S> operator()(S u, S v) const {
    const S w = g * u + h * v + S(1);
    return Vec2<S>((a * u + b * v + c) / w, (d * u + e * v + f) / w);
  }
};

}  // namespace

template <typename S>
Status SquareMarkerDetector<S>::init(const CameraModel<S>& camera, const SquareMarkerParams& params) {
  QuadScanParams scan;
  scan.min_side_px = params.min_side_px;
  scan.min_contrast = params.min_contrast;
  scan.max_edge_rms_px = params.max_edge_rms_px;
  scan.max_trace_steps = params.max_trace_steps;
  const Status st = scan_.init(camera, scan);
  if (st != Status::kOk) return st;
  camera_ = camera;
  params_ = params;
  return Status::kOk;
}

template <typename S>
Status SquareMarkerDetector<S>::detect(const GreyImageView& image, SquareMarkerDetection<S>* out) {
  decoded_ = 0;
  if (out == nullptr) return Status::kInvalidArgument;
  Status st = scan_.start(image);
  if (st != Status::kOk) return st;
  bool found = false;
  SquareMarkerDetection<S> best;
  Quad<S> quad;
  while ((st = scan_.next(&quad)) == Status::kOk) {
    SquareMarkerDetection<S> d;
    for (int k = 0; k < 4; ++k) d.corner_uv[k] = quad.corner_uv[k];
    d.side_px = quad.side_px;
    d.contrast = quad.contrast;
    d.edge_rms_px = quad.edge_rms_px;
    if (!decode(image, &d)) continue;
    ++decoded_;
    if (!found || d.side_px > best.side_px) best = d;
    found = true;
  }
  // A marker found already is one; a search cut short finds nothing.
  if (!found) return st == Status::kBudgetExhausted ? st : Status::kNotFound;
  *out = best;
  return Status::kOk;
}

// The code names the corners: of the four ways to take the detected corners
// as the marker's top-left, top-right, bottom-right and bottom-left, the one
// under which all nine cells read as kSquareMarkerCode. Cells are read
// against the midpoint of the border's black and the margin's white, and a
// cell nearer the midpoint than a fifth of the contrast refuses the reading.
template <typename S>
bool SquareMarkerDetector<S>::decode(const GreyImageView& image, SquareMarkerDetection<S>* d) const {
  Vec2<S> X[4];
  for (int k = 0; k < 4; ++k)
    if (camera_.unproject(d->corner_uv[k], X[k], nullptr) != Status::kOk) return false;
  auto sample = [&](const UnitToQuad<S>& H, S u, S v, float* value) {
    const Vec2<S> xn = H(u, v);
    Vec2<S> uv;
    if (camera_.project(Vec3<S>(xn.x(), xn.y(), S(1)), uv, nullptr) != Status::kOk) return false;
    return detail::bilinear(image, float(uv.x()), float(uv.y()), value);
  };
  // Black and white levels: the middle of the border and of the margin.
  const UnitToQuad<S> H0(X);
  if (!H0.valid) return false;
  float black = 0.0f, white = 0.0f;
  int nb = 0, nw = 0;
  const S mid_border = S(0.5 * kSquareMarkerBorder), mid_margin = S(-0.5 * kSquareMarkerMargin);
  for (int t = 0; t < 5; ++t) {
    const S along = S(0.1) + S(0.2) * S(t);
    const S ring_b[4][2] = {{along, mid_border}, {S(1) - mid_border, along}, {along, S(1) - mid_border}, {mid_border, along}};
    const S ring_w[4][2] = {{along, mid_margin}, {S(1) - mid_margin, along}, {along, S(1) - mid_margin}, {mid_margin, along}};
    for (int s = 0; s < 4; ++s) {
      float value;
      if (sample(H0, ring_b[s][0], ring_b[s][1], &value)) {
        black += value;
        ++nb;
      }
      if (sample(H0, ring_w[s][0], ring_w[s][1], &value)) {
        white += value;
        ++nw;
      }
    }
  }
  if (nb < 16 || nw < 10) return false;
  black /= float(nb);
  white /= float(nw);
  if (white - black < float(params_.min_contrast)) return false;
  const float mid = 0.5f * (black + white), doubt = 0.2f * (white - black);
  const S cell = S((1.0 - 2.0 * kSquareMarkerBorder) / 3.0);
  for (int r = 0; r < 4; ++r) {
    Vec2<S> Xr[4];
    for (int k = 0; k < 4; ++k) Xr[k] = X[(k + r) % 4];
    const UnitToQuad<S> H(Xr);
    if (!H.valid) return false;
    bool match = true;
    for (int c = 0; c < 9 && match; ++c) {
      const S u0 = S(kSquareMarkerBorder) + cell * S(c % 3), v0 = S(kSquareMarkerBorder) + cell * S(c / 3);
      float sum = 0.0f;
      int got = 0;
      for (int sy = 1; sy <= 3; ++sy)
        for (int sx = 1; sx <= 3; ++sx) {
          float value;
          if (sample(H, u0 + cell * S(sx) / S(4), v0 + cell * S(sy) / S(4), &value)) {
            sum += value;
            ++got;
          }
        }
      if (got < 9) return false;
      const float level = sum / float(got);
      if (std::fabs(level - mid) < doubt) return false;
      match = (level < mid) == (kSquareMarkerCode[c] != 0);
    }
    if (match) {
      Vec2<S> uv[4];
      for (int k = 0; k < 4; ++k) uv[k] = d->corner_uv[(k + r) % 4];
      for (int k = 0; k < 4; ++k) d->corner_uv[k] = uv[k];
      d->contrast = white - black;
      return true;
    }
  }
  return false;
}

template <typename S>
Status squareMarkerReferencePoints(const SquareMarkerDetection<S>& marker, S side_m,
                                   const Vec3<S>& centre_W, ReferencePoint<S> out[4]) {
  if (out == nullptr || !(side_m > S(0)) || !std::isfinite(side_m) || !centre_W.allFinite())
    return Status::kInvalidArgument;
  constexpr int kU[4] = {0, 1, 1, 0}, kV[4] = {0, 0, 1, 1};
  for (int k = 0; k < 4; ++k) {
    out[k].X_W = centre_W + side_m * Vec3<S>(S(kU[k]) - S(0.5), S(kV[k]) - S(0.5), S(0));
    out[k].uv = marker.corner_uv[k];
  }
  return Status::kOk;
}

template class SquareMarkerDetector<float>;
template class SquareMarkerDetector<double>;
template Status squareMarkerReferencePoints<float>(const SquareMarkerDetection<float>&, float,
                                                   const Vec3<float>&, ReferencePoint<float>[4]);
template Status squareMarkerReferencePoints<double>(const SquareMarkerDetection<double>&, double,
                                                    const Vec3<double>&, ReferencePoint<double>[4]);

}  // namespace didslam
