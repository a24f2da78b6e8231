// The simulation port: CameraPort's hooks over the renderer.
#include <didslam/rotation.hpp>
#include <didslam/sim/synthetic_camera.hpp>

#include <cmath>

namespace didslam::sim {

CameraIntrinsics<double> defaultIntrinsics(int width, int height) {
  CameraIntrinsics<double> k;
  k.width = width;
  k.height = height;
  // f scales with the width so every resolution sees the same horizontal
  // field of view (320 px at the paper's 424).
  k.fx = k.fy = 320.0 * double(width) / 424.0;
  k.cx = 0.5 * double(width - 1);
  k.cy = 0.5 * double(height - 1);
  k.k1 = -0.1;
  return k;
}

namespace {

bool sizeInRange(int w, int h) { return w >= 1 && h >= 1 && w <= kMaxRenderWidth && h <= kMaxRenderHeight; }

// A calibration the renderer can use: valid, and its distortion invertible at
// the four image corners (where it is strongest for radial distortion).
bool usableIntrinsics(const CameraIntrinsics<double>& k) {
  CameraModel<double> model;
  if (model.init(k) != Status::kOk) return false;
  const double us[2] = {0.0, double(k.width - 1)}, vs[2] = {0.0, double(k.height - 1)};
  for (double u : us)
    for (double v : vs) {
      Vec2<double> xn;
      if (model.unproject(Vec2<double>(u, v), xn, nullptr) != Status::kOk) return false;
    }
  return true;
}

}  // namespace

SyntheticCamera::SyntheticCamera(const SyntheticCameraConfig& config, std::uint8_t* buffer,
                                 std::size_t capacity_bytes)
    : config_(config),
      buffer_(buffer),
      capacity_bytes_(capacity_bytes),
      scene_(config.seed, config.switches),
      intrinsics_(config.intrinsics.width == 0 ? defaultIntrinsics(config.width, config.height)
                                               : config.intrinsics),
      fps_(config.fps) {}

Status SyntheticCamera::doOpen() {
  const SyntheticCameraConfig& c = config_;
  if (buffer_ == nullptr || !sizeInRange(c.width, c.height) || !(c.fps > 0.0) || !std::isfinite(c.fps) ||
      c.frame_count < 1 || !(c.noise_sigma >= 0.0) || !std::isfinite(c.noise_sigma) ||
      !(std::fabs(c.shake.degrees) <= 180.0) || c.shake.frames < 0)
    return Status::kInvalidArgument;
  const CameraIntrinsics<double> k =
      c.intrinsics.width == 0 ? defaultIntrinsics(c.width, c.height) : c.intrinsics;
  if (k.width != c.width || k.height != c.height || !usableIntrinsics(k)) return Status::kInvalidArgument;
  if (capacity_bytes_ < std::size_t(c.width) * std::size_t(c.height)) return Status::kUnsupportedFormat;
  intrinsics_ = k;
  fps_ = c.fps;
  next_frame_ = 0;
  return Status::kOk;
}

Status SyntheticCamera::doConfigure(const CameraRequest& request, CameraFormat* granted) {
  const int w = request.width == 0 ? intrinsics_.width : request.width;
  const int h = request.height == 0 ? intrinsics_.height : request.height;
  CameraIntrinsics<double> k = intrinsics_;
  if (w != intrinsics_.width || h != intrinsics_.height) {
    // A user calibration belongs to one size; only the default one rescales.
    if (config_.intrinsics.width != 0 || !sizeInRange(w, h) ||
        capacity_bytes_ < std::size_t(w) * std::size_t(h))
      return Status::kUnsupportedFormat;
    k = defaultIntrinsics(w, h);
    if (!usableIntrinsics(k)) return Status::kUnsupportedFormat;
  }
  intrinsics_ = k;
  if (request.fps > 0.0) fps_ = request.fps;
  granted->width = w;
  granted->height = h;
  granted->fps = fps_;
  return Status::kOk;
}

// Frames are rendered on demand: starting, releasing and stopping move
// nothing but CameraPort's state.
Status SyntheticCamera::doStart() { return Status::kOk; }

Status SyntheticCamera::doAcquire(int /*timeout_ms: rendering never waits*/, Frame* frame) {
  if (next_frame_ >= config_.frame_count) return Status::kEndOfStream;
  const int index = next_frame_;
  Pose<double> T_WC;
  if (groundTruth(index, &T_WC) != Status::kOk) return Status::kBadData;  // not reached: index in range
  const double t_s = double(frameTime(index)) * 1e-9;
  const SceneFrame state = scene_.frameState(static_cast<std::uint32_t>(index), t_s);
  const MutableGreyImageView image{buffer_, intrinsics_.width, intrinsics_.height, intrinsics_.width};
  RenderOptions options;
  options.noise_sigma = static_cast<float>(config_.noise_sigma);
  options.noise_seed = config_.seed;
  options.frame_index = static_cast<std::uint32_t>(index);
  // open() checked the distortion inverts at the corners, so every pixel
  // converges; a failure would be a corrupt frame, skipped like a camera's.
  const Status s = renderImage(scene_, state, intrinsics_, T_WC, image, options);
  ++next_frame_;
  if (s != Status::kOk) return Status::kBadData;
  frame->image = image.view();
  frame->timestamp_ns = frameTime(index);
  frame->sequence = static_cast<std::uint32_t>(index);
  return Status::kOk;
}

Status SyntheticCamera::doRelease() { return Status::kOk; }

Status SyntheticCamera::doStop() { return Status::kOk; }

void SyntheticCamera::doClose() {}

int SyntheticCamera::referencePoints(ReferencePoint<double>* out, int max) const {
  CameraModel<double> model;
  if (out == nullptr || max <= 0 || model.init(intrinsics_) != Status::kOk) return 0;
  Pose<double> T_WC;
  if (groundTruth(0, &T_WC) != Status::kOk) return 0;
  const Mat3<double> R_CW = rotationMatrix<double>(T_WC.q_WC).transpose();
  Vec3<double> corners_W[4];
  Scene::markerCorners(corners_W);
  ReferencePoint<double> points[4];
  for (int j = 0; j < 4; ++j) {
    Vec2<double> uv;
    if (model.project(R_CW * (corners_W[j] - T_WC.r_WC), uv, nullptr) != Status::kOk ||
        !model.inImage(uv, 0.0))
      return 0;
    points[j].X_W = corners_W[j];
    points[j].uv = uv;
  }
  const int n = max < 4 ? max : 4;
  for (int j = 0; j < n; ++j) out[j] = points[j];
  return n;
}

Status SyntheticCamera::groundTruth(int index, Pose<double>* T_WC) const {
  if (T_WC == nullptr) return Status::kInvalidArgument;
  if (index < 0 || index >= config_.frame_count) return Status::kNotFound;
  *T_WC = shakenPose(trajectoryPose(config_.trajectory, double(frameTime(index)) * 1e-9),
                     config_.shake, index);
  return Status::kOk;
}

std::int64_t SyntheticCamera::frameTime(int index) const {
  return static_cast<std::int64_t>(std::llround(double(index) * 1e9 / fps_));
}

}  // namespace didslam::sim
