// SPEC §8a: one relocalisation attempt — the relocalisation map's patches
// paired with the frame's corners, PnP with RANSAC over minimal sets, the
// pose kept only with the support of its inliers.
#include <didslam/relocalisation.hpp>

#include <didslam/active_search.hpp>
#include <didslam/rotation.hpp>
#include <didslam/zncc.hpp>

#include "frontend/zncc_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <new>

namespace didslam {

namespace {

constexpr std::size_t alignUp(std::size_t n) { return (n + 15) & ~std::size_t(15); }

/// RANSAC's samples: a linear congruential sequence (Numerical Recipes'
/// constants) seeded by the attempt and the pass, so the same frame gives
/// the same samples run after run and the next attempt other ones.
class SampleSequence {
 public:
  explicit SampleSequence(std::uint32_t seed) : state_(seed) {}
  int below(int n) {
    state_ = state_ * 1664525u + 1013904223u;
    return int((state_ >> 8) % std::uint32_t(n));  // the low bits of an LCG cycle short
  }

 private:
  std::uint32_t state_;
};

/// The workspace, carved in order: the detector's, then the corners, the
/// occupancy (all empty: every cell is scanned) and the pairs.
template <typename S>
struct Workspace {
  void* detector = nullptr;
  Corner* corners = nullptr;
  std::uint8_t* occupied = nullptr;
  int* corner_of = nullptr;  ///< per map slot: its corner, or -1
  float* score_of = nullptr; ///< per map slot: its ZNCC there
  int* paired = nullptr;     ///< the slots holding a pair (by ZNCC for RANSAC), then the verified
  S* uv_of = nullptr;        ///< per map slot: its pixel (2 values), the corner's, then verified
};

template <typename S>
bool carve(void* workspace, std::size_t bytes, int capacity, Workspace<S>& w) {
  unsigned char* p = static_cast<unsigned char*>(workspace);
  std::size_t at = 0;
  auto take = [&](std::size_t n) {
    unsigned char* q = p + at;
    at = alignUp(at + n);
    return q;
  };
  w.detector = take(CornerDetector::kWorkspaceBytes);
  w.corners = reinterpret_cast<Corner*>(take(sizeof(Corner) * kRelocMaxCorners));
  w.occupied = take(std::size_t(CornerDetector::kMaxCells));
  w.corner_of = reinterpret_cast<int*>(take(sizeof(int) * std::size_t(capacity)));
  w.score_of = reinterpret_cast<float*>(take(sizeof(float) * std::size_t(capacity)));
  w.paired = reinterpret_cast<int*>(take(sizeof(int) * std::size_t(capacity)));
  w.uv_of = reinterpret_cast<S*>(take(2 * sizeof(S) * std::size_t(capacity)));
  return at <= bytes;
}

/// The distorted pixel of X_W seen from T_WC (R_CW its rotation, world to
/// camera); false when X_W is not in front of the camera or does not project.
template <typename S>
bool projectPoint(const CameraModel<S>& camera, const Pose<S>& T_WC, const Mat3<S>& R_CW,
                  const Vec3<S>& X_W, Vec2<S>& uv) {
  const Vec3<S> p_C = R_CW * (X_W - T_WC.r_WC);
  return p_C(2) > S(0) && camera.project(p_C, uv, nullptr) == Status::kOk;
}

/// True when X_W projects within max_px of uv from T_WC; *e2 receives the
/// squared pixel error.
template <typename S>
bool supports(const CameraModel<S>& camera, const Pose<S>& T_WC, const Mat3<S>& R_CW,
              const Vec3<S>& X_W, const Vec2<S>& uv, S max_px, S* e2) {
  Vec2<S> uv_hat;
  if (!projectPoint<S>(camera, T_WC, R_CW, X_W, uv_hat)) return false;
  *e2 = (uv_hat - uv).squaredNorm();
  return *e2 <= max_px * max_px;
}

}  // namespace

template <typename Config>
Status relocalise(const CameraModel<typename Config::Scalar>& camera,
                  const CornerDetectorParams& detector_params,
                  const RelocalisationMap<Config>& map, const GreyImageView& image,
                  const Pose<typename Config::Scalar>& last_pose,
                  const RelocalisationParams<typename Config::Scalar>& params,
                  std::uint32_t attempt, void* workspace, std::size_t workspace_bytes,
                  RelocalisationResult<typename Config::Scalar>* out) {
  using S = typename Config::Scalar;
  constexpr int kCap = RelocalisationMap<Config>::kCapacity > 0
                           ? RelocalisationMap<Config>::kCapacity : 1;
  if (out == nullptr || workspace == nullptr || !image.valid() || !camera.valid())
    return Status::kInvalidArgument;
  Workspace<S> w;
  if (!carve(workspace, workspace_bytes, kCap, w)) return Status::kInvalidArgument;
  *out = RelocalisationResult<S>{};
  const int n_points = map.count();
  if (n_points < params.min_inliers) return Status::kNotFound;

  // Corners over the whole frame, every cell, none occupied — on its even
  // rows only (a view of twice the stride): the detector's fixed work per
  // pixel over a full 752x480 frame is 26 M instructions, over half of it
  // 13 M; a corner's row is then known to a pixel, and pairing tries both.
  const GreyImageView even_rows{image.data, image.width, image.height / 2, image.stride * 2};
  CornerDetectorParams every_cell = detector_params;
  every_cell.cell_size_px = std::max(CornerDetector::kMinCellSize_px, detector_params.cell_size_px / 2);
  CornerDetector detector;
  if (detector.init(every_cell) != Status::kOk) return Status::kInvalidArgument;
  const int cells = detector.gridCols(even_rows.width) * detector.gridRows(even_rows.height);
  every_cell.max_cells_per_call = cells;
  if (detector.init(every_cell) != Status::kOk) return Status::kInvalidArgument;
  for (int k = 0; k < cells; ++k) w.occupied[k] = 0;
  int n_corners = 0;
  if (detector.detect(even_rows, w.occupied, cells, nullptr, 0, 0, w.corners, kRelocMaxCorners,
                      n_corners, w.detector) != Status::kOk)
    return Status::kInvalidArgument;
  for (int c = 0; c < n_corners; ++c) w.corners[c].y_px *= 2;
  out->corners = n_corners;
  if (n_corners < params.min_inliers) return Status::kNotFound;

  // The image's share of each corner's two windows (its even row and the odd
  // one below) is the same for every point scored there: computed once, in
  // the detector's workspace, idle from here on, when it holds them (on the
  // host's 752x480 it does; a smaller build scores each pair whole). The
  // same integer sums either way, so the same scores bit for bit.
  using frontend::detail::WindowSums;
  constexpr int kNoWindow = -1;  // a window that leaves the image: zncc()'s kOutsideImage
  WindowSums* const windows =
      sizeof(WindowSums) * 2 * std::size_t(n_corners) <= CornerDetector::kWorkspaceBytes
          ? static_cast<WindowSums*>(w.detector)
          : nullptr;
  if (windows != nullptr) {
    for (int k = 0; k < 2 * n_corners; ++k) {
      const int x = w.corners[k / 2].x_px, y = w.corners[k / 2].y_px + k % 2;
      WindowSums* const ws = ::new (static_cast<void*>(windows + k)) WindowSums{};
      if (!patchFits(image, x, y)) {
        ws->sb = kNoWindow;
        continue;
      }
      *ws = frontend::detail::windowSums(image.row(y - Patch::kHalf) + (x - Patch::kHalf),
                                         image.stride);
    }
  }
  // zncc(patch, image, x, y) of corner c's window dy, from its window sums
  // when they are kept; false where the window leaves the image.
  auto score_at = [&](const Patch& patch, int c, int dy, float& score) {
    const int x = w.corners[c].x_px, y = w.corners[c].y_px + dy;
    if (windows == nullptr) return zncc(patch, image, x, y, score) == Status::kOk;
    const WindowSums& ws = windows[2 * c + dy];
    if (ws.sb == kNoWindow) return false;
    const std::int32_t sab = frontend::detail::crossSum(
        patch, image.row(y - Patch::kHalf) + (x - Patch::kHalf), image.stride);
    score = frontend::detail::znccFromSums(patch, ws.sb, ws.sbb, sab);
    return true;
  };

  const Mat3<S> R_last = rotationMatrix<S>(last_pose.q_WC).transpose();
  PnPParams<S> hypothesis_pnp;
  hypothesis_pnp.max_rms_px = params.inlier_px;
  hypothesis_pnp.max_iterations = 10;  // four exact pairs converge in a few
  auto corner_uv = [&](int c) {
    return Vec2<S>(S(w.corners[c].x_px), S(w.corners[c].y_px));
  };
  auto pixel = [&](int j) { return Vec2<S>(w.uv_of[2 * j], w.uv_of[2 * j + 1]); };

  // One pass an attempt, which keeps an attempt's work bounded: even
  // attempts pair points only with corners near their projection at the
  // last pose, odd ones with any corner. (`do ... while (false)`: a pass
  // that finds no pose leaves it with `continue`.)
  do {
    const bool near = attempt % 2 == 0;
    const std::uint32_t pass = near ? 0u : 1u;
    // Pair each point with the corner its patch correlates best with.
    for (int j = 0; j < n_points; ++j) {
      w.corner_of[j] = -1;
      w.score_of[j] = kZnccNoScore;
      Patch patch;
      if (patch.assign(map[j].pixels) != Status::kOk || patch.flat()) continue;
      Vec2<S> uv_last = Vec2<S>::Zero();  // where the last pose saw it
      if (near) {
        if (!projectPoint<S>(camera, last_pose, R_last, map[j].X_W, uv_last))
          continue;  // behind the last pose: not near it
      }
      for (int c = 0; c < n_corners; ++c) {
        if (near && (corner_uv(c) - uv_last).cwiseAbs().maxCoeff() > params.near_radius_px)
          continue;
        for (int dy = 0; dy < 2; ++dy) {  // the even row found and the odd one below
          float score = kZnccNoScore;
          const int x = w.corners[c].x_px, y = w.corners[c].y_px + dy;
          if (!score_at(patch, c, dy, score) || !(score > w.score_of[j])) continue;
          w.score_of[j] = score;
          w.corner_of[j] = c;
          w.uv_of[2 * j] = S(x);
          w.uv_of[2 * j + 1] = S(y);
        }
      }
      if (w.score_of[j] < params.min_zncc) w.corner_of[j] = -1;
    }
    // A corner is one point: it keeps the best-scoring (ties, the lower slot).
    int n_pairs = 0;
    for (int j = 0; j < n_points; ++j) {
      if (w.corner_of[j] < 0) continue;
      bool best = true;
      for (int k = 0; k < n_points && best; ++k)
        if (k != j && w.corner_of[k] == w.corner_of[j] &&
            (w.score_of[k] > w.score_of[j] || (w.score_of[k] == w.score_of[j] && k < j)))
          best = false;
      if (best) w.paired[n_pairs++] = j;
    }
    out->pairs = n_pairs;
    if (n_pairs < params.min_inliers) continue;
    // RANSAC over minimal sets of 4 pairs, drawn best-correlated first
    // (PROSAC's ordering, Chum & Matas 2005): pairs by ZNCC, highest first
    // (ties: the lower slot), and iteration `it` draws from the first
    // 4 + it of them. Among look-alikes (a checkerboard) a point's own
    // corner correlates best more often than any other, so the first sets
    // are the likeliest right ones.
    for (int k = 1; k < n_pairs; ++k)
      for (int i = k; i > 0 && w.score_of[w.paired[i]] > w.score_of[w.paired[i - 1]]; --i)
        std::swap(w.paired[i], w.paired[i - 1]);
    SampleSequence samples(0x9E3779B9u ^ (attempt * 2654435761u) ^ pass);
    Pose<S> best_pose;
    int best_support = 0;
    for (int it = 0; it < params.ransac_iterations && best_support < n_pairs; ++it) {
      const int pool = std::min(n_pairs, kPnPMinPoints + it);
      int pick[kPnPMinPoints];
      for (int a = 0; a < kPnPMinPoints; ++a) {
        bool fresh = false;
        while (!fresh) {  // pool >= 4 distinct pairs: ends
          pick[a] = samples.below(pool);
          fresh = true;
          for (int b = 0; b < a; ++b) fresh = fresh && pick[b] != pick[a];
        }
      }
      ReferencePoint<S> minimal[kPnPMinPoints];
      for (int a = 0; a < kPnPMinPoints; ++a) {
        const int j = w.paired[pick[a]];
        minimal[a].X_W = map[j].X_W;
        minimal[a].uv = pixel(j);
      }
      PnPResult<S> pnp;
      ++out->hypotheses;
      if (solvePnP<S>(camera, minimal, kPnPMinPoints, hypothesis_pnp, &pnp) != Status::kOk)
        continue;
      const Mat3<S> R_CW = rotationMatrix<S>(pnp.T_WC.q_WC).transpose();
      int support = 0;
      for (int k = 0; k < n_pairs; ++k) {
        const int j = w.paired[k];
        S e2 = S(0);
        support += supports<S>(camera, pnp.T_WC, R_CW, map[j].X_W, pixel(j), params.inlier_px,
                               &e2) ? 1 : 0;
      }
      if (support > best_support) {
        best_support = support;
        best_pose = pnp.T_WC;
      }
    }
    if (best_support < params.min_inliers) continue;

    // Refine on the inliers, then take the inliers of the refined pose.
    auto collect = [&](const Pose<S>& T) {
      const Mat3<S> R_CW = rotationMatrix<S>(T.q_WC).transpose();
      int n = 0;
      S sum_e2 = S(0);
      for (int k = 0; k < n_pairs && n < kPnPMaxPoints; ++k) {
        const int j = w.paired[k];
        S e2 = S(0);
        if (!supports<S>(camera, T, R_CW, map[j].X_W, pixel(j), params.inlier_px, &e2)) continue;
        out->inliers[n].X_W = map[j].X_W;
        out->inliers[n].uv = pixel(j);
        out->slots[n] = j;
        sum_e2 += e2;
        ++n;
      }
      out->n_inliers = n;
      out->rms_px = n > 0 ? std::sqrt(sum_e2 / S(n)) : S(0);
      return n;
    };
    PnPParams<S> refine_pnp;
    refine_pnp.max_rms_px = params.inlier_px;
    auto refineOnInliers = [&](const Pose<S>& T) {
      collect(T);
      PnPResult<S> refined;
      if (out->n_inliers >= kPnPMinPoints &&
          solvePnP<S>(camera, out->inliers, out->n_inliers, refine_pnp, &refined) == Status::kOk &&
          collect(refined.T_WC) >= params.min_inliers) {
        out->T_WC = refined.T_WC;
        return true;
      }
      out->T_WC = T;
      return collect(T) >= params.min_inliers;
    };
    if (!refineOnInliers(best_pose)) continue;
    // Check the pose by every point it should see, not by the pairs alone:
    // each point projecting into the image is searched within ~inlier_px of
    // its projection. A wrong pose (a map point's look-alike, a bad map
    // point fitted exactly by four pairs) finds few of them; the right one
    // most, and they, sub-pixel, are its inliers for a last refinement.
    const Mat3<S> R_CW = rotationMatrix<S>(out->T_WC.q_WC).transpose();
    ActiveSearchParams<S> guided;
    guided.max_search_area_px = S(400);
    guided.tau_ncc = params.min_zncc;
    const S sigma_g = params.inlier_px * S(0.5);
    const Mat2<S> S_guided = Mat2<S>::Identity() * (sigma_g * sigma_g);
    int visible = 0, verified = 0;
    for (int j = 0; j < n_points; ++j) {
      Vec2<S> uv;
      if (!projectPoint<S>(camera, out->T_WC, R_CW, map[j].X_W, uv) ||
          !camera.inImage(uv, S(Patch::kHalf + 1)))
        continue;
      ++visible;
      Patch patch;
      PatchMatch<S> match;
      if (patch.assign(map[j].pixels) != Status::kOk ||
          activeSearch<S>(patch, image, uv, S_guided, guided, match) != Status::kOk ||
          match.outcome != MatchOutcome::kMatched)
        continue;
      w.uv_of[2 * j] = match.z(0);
      w.uv_of[2 * j + 1] = match.z(1);
      w.paired[verified++] = j;
    }
    out->verified = verified;
    out->visible = visible;
    if (verified < params.min_inliers ||
        S(verified) < params.min_verified_fraction * S(visible))
      continue;
    n_pairs = verified;
    if (!refineOnInliers(out->T_WC)) continue;
    out->near_pass = near;
    return Status::kOk;
  } while (false);
  out->n_inliers = 0;
  return Status::kNotFound;
}

template Status relocalise<ConfigF>(const CameraModel<float>&, const CornerDetectorParams&,
                                    const RelocalisationMap<ConfigF>&, const GreyImageView&,
                                    const Pose<float>&, const RelocalisationParams<float>&,
                                    std::uint32_t, void*, std::size_t,
                                    RelocalisationResult<float>*);
template Status relocalise<ConfigD>(const CameraModel<double>&, const CornerDetectorParams&,
                                    const RelocalisationMap<ConfigD>&, const GreyImageView&,
                                    const Pose<double>&, const RelocalisationParams<double>&,
                                    std::uint32_t, void*, std::size_t,
                                    RelocalisationResult<double>*);

}  // namespace didslam
