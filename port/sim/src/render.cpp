// The per-pixel loop: undistort, cast, sample, add noise, quantise.
#include <didslam/rotation.hpp>
#include <didslam/sim/random.hpp>
#include <didslam/sim/render.hpp>

#include <cmath>

namespace didslam::sim {

namespace {

/// Radial–tangential distortion in float, the same polynomial as
/// CameraModel::distort (OpenCV), inlined for the per-pixel Newton step.
struct Distortion {
  float k1, k2, k3, p1, p2;

  bool isIdentity() const { return k1 == 0.0f && k2 == 0.0f && k3 == 0.0f && p1 == 0.0f && p2 == 0.0f; }

  // Newton on d(x_n) = x_d from (*xn, *yn); true when the residual is below
  // tol (normalised units) within the iteration bound.
  bool undistort(float xd, float yd, float tol, float* xn, float* yn) const {
    constexpr int kMaxIterations = 12;
    float x = *xn, y = *yn;
    for (int it = 0; it < kMaxIterations; ++it) {
      const float r2 = x * x + y * y;
      const float radial = 1.0f + r2 * (k1 + r2 * (k2 + r2 * k3));
      const float dradial = k1 + r2 * (2.0f * k2 + 3.0f * r2 * k3);
      const float ex = x * radial + 2.0f * p1 * x * y + p2 * (r2 + 2.0f * x * x) - xd;
      const float ey = y * radial + p1 * (r2 + 2.0f * y * y) + 2.0f * p2 * x * y - yd;
      if (ex * ex + ey * ey <= tol * tol) {
        *xn = x;
        *yn = y;
        return true;
      }
      const float cross = 2.0f * x * y * dradial + 2.0f * p1 * x + 2.0f * p2 * y;
      const float j00 = radial + 2.0f * x * x * dradial + 2.0f * p1 * y + 6.0f * p2 * x;
      const float j11 = radial + 2.0f * y * y * dradial + 6.0f * p1 * y + 2.0f * p2 * x;
      const float det = j00 * j11 - cross * cross;
      if (!(det > 0.0f)) return false;  // folded over
      x -= (j11 * ex - cross * ey) / det;
      y -= (-cross * ex + j00 * ey) / det;
    }
    return false;
  }
};

// Near-Gaussian unit noise from one 64-bit draw: the sum of its four 16-bit
// quarters (Irwin–Hall, n = 4), centred and scaled to sd 1. One hash per
// pixel, no log or trig: cheap enough for a microcontroller.
float unitNoise(std::uint64_t key) {
  const std::uint64_t h = Random(key).next();
  const float sum = static_cast<float>((h & 0xFFFFu) + ((h >> 16) & 0xFFFFu) + ((h >> 32) & 0xFFFFu) + (h >> 48));
  return (sum - 131070.0f) * (1.0f / 37837.2f);  // mean 4 * 32767.5, sd 65536 / sqrt(3)
}

int normalAxis(Surface s) {
  switch (s) {
    case Surface::kLeftWall:
    case Surface::kRightWall: return 0;
    case Surface::kFloor:
    case Surface::kCeiling: return 1;
    default: return 2;
  }
}

}  // namespace

Status renderImage(const Scene& scene, const SceneFrame& frame, const CameraIntrinsics<double>& k,
                   const Pose<double>& T_WC, const MutableGreyImageView& out, const RenderOptions& options) {
  CameraModel<double> model;
  if (!out.valid() || model.init(k) != Status::kOk) return Status::kInvalidArgument;
  if (out.width != k.width || out.height != k.height || out.width > kMaxRenderWidth ||
      out.height > kMaxRenderHeight)
    return Status::kInvalidArgument;
  if (!T_WC.r_WC.allFinite() || !T_WC.q_WC.allFinite() || !(T_WC.q_WC.norm() > 0.0))
    return Status::kNonFinite;

  // Float from here: metres in a room of a few metres and normalised
  // coordinates below 2 keep float's relative 6e-8 far under a pixel.
  const Mat3<float> R_WC = rotationMatrix<double>(T_WC.q_WC / T_WC.q_WC.norm()).cast<float>();
  const Vec3<float> r_WC = T_WC.r_WC.cast<float>();
  const float fx = static_cast<float>(k.fx), fy = static_cast<float>(k.fy);
  const float cx = static_cast<float>(k.cx), cy = static_cast<float>(k.cy);
  const float inv_fx = 1.0f / fx, inv_fy = 1.0f / fy;
  const Distortion dist{static_cast<float>(k.k1), static_cast<float>(k.k2), static_cast<float>(k.k3),
                        static_cast<float>(k.p1), static_cast<float>(k.p2)};
  const bool distorted = !dist.isIdentity();
  const float tol = 1e-3f / (fx > fy ? fx : fy);  // 1e-3 px, as CameraModel<float>
  const bool noisy = options.noise_sigma > 0.0f;
  const std::uint64_t frame_key = options.noise_seed ^ (0x9E3779B97F4A7C15ull * (std::uint64_t(options.frame_index) + 1u));

  bool all_converged = true;
  TextureCache cache;  // lattice cells shared by neighbouring pixels
  for (int v = 0; v < out.height; ++v) {
    std::uint8_t* row = out.row(v);
    const float yd = (static_cast<float>(v) - cy) * inv_fy;
    // The row's first pixel starts Newton at x_d (the distortion is near
    // identity); every other pixel starts at its left neighbour's solution,
    // which is within a pixel of its own: one or two steps.
    float xn = (0.0f - cx) * inv_fx, yn = yd;
    for (int u = 0; u < out.width; ++u) {
      const float xd = (static_cast<float>(u) - cx) * inv_fx;
      if (!distorted) {
        xn = xd;
        yn = yd;
      } else if (!dist.undistort(xd, yd, tol, &xn, &yn)) {
        all_converged = false;
        row[u] = 0;
        xn = xd;
        yn = yd;
        continue;
      }
      const Vec3<float> d_W = R_WC * Vec3<float>(xn, yn, 1.0f);
      const RayHit hit = scene.castRay(frame, r_WC, d_W);
      float g = 0.0f;
      if (hit.surface != Surface::kNone) {
        // Pixel footprint on the surface: distance / f, stretched by the
        // obliquity 1 / cos(incidence); |d_W|² = x_n² + y_n² + 1.
        const float d_normal = std::fabs(d_W(normalAxis(hit.surface)));
        const float footprint = hit.t * (xn * xn + yn * yn + 1.0f) / (fx * (d_normal > 1e-3f ? d_normal : 1e-3f));
        g = scene.intensity(frame, hit.surface, hit.s_m, hit.t_m, footprint, &cache);
      }
      if (noisy) {
        const std::uint64_t pixel = std::uint64_t(v) * std::uint64_t(out.width) + std::uint64_t(u);
        g += options.noise_sigma * unitNoise(frame_key ^ (pixel * 0xD1B54A32D192ED03ull));
      }
      g = g < 0.0f ? 0.0f : (g > 255.0f ? 255.0f : g);
      row[u] = static_cast<std::uint8_t>(g + 0.5f);
    }
  }
  return all_converged ? Status::kOk : Status::kNotConverged;
}

}  // namespace didslam::sim
