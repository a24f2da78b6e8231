// The scenarios of `didslam run` that break tracking (frame_disturbance.hpp).
#include "frame_disturbance.hpp"

#include <cmath>
#include <cstring>

namespace didslam::tool {

const char* toString(Disturbance d) {
  switch (d) {
    case Disturbance::kNone: return "none";
    case Disturbance::kCover: return "cover";
    case Disturbance::kFreeze: return "freeze";
    case Disturbance::kBlank: return "blank";
    case Disturbance::kTurn: return "shake";
  }
  return "?";
}

Status FrameDisturbance::add(Disturbance kind, long start, long frames, double degrees) {
  if (kind == Disturbance::kNone || start < 1 || frames < 1 || overlapping(start, frames) != nullptr ||
      !(std::fabs(degrees) <= 180.0))
    return Status::kInvalidArgument;
  if (count_ == kMaxRanges) return Status::kCapacityExceeded;
  DisturbanceRange& r = ranges_[count_++];
  r.kind = kind;
  r.start = start;
  r.frames = frames;
  r.applied = 0;
  r.degrees = degrees;
  return Status::kOk;
}

const DisturbanceRange* FrameDisturbance::overlapping(long start, long frames) const {
  for (int i = 0; i < count_; ++i)
    if (start < ranges_[i].end() && ranges_[i].start < start + frames) return &ranges_[i];
  return nullptr;
}

bool FrameDisturbance::hasFreeze() const { return freezeAhead(-1); }

bool FrameDisturbance::freezeAhead(long index) const {
  for (int i = 0; i < count_; ++i)
    if (ranges_[i].kind == Disturbance::kFreeze && ranges_[i].start > index) return true;
  return false;
}

std::size_t FrameDisturbance::bufferBytes(int width, int height) const {
  if (count_ == 0 || width <= 0 || height <= 0) return 0;
  return std::size_t(width) * std::size_t(height) * (hasFreeze() ? 2 : 1);
}

void FrameDisturbance::setPinhole(double fx, double fy, double cx, double cy) {
  const bool ok = fx > 0.0 && fy > 0.0 && std::isfinite(fx) && std::isfinite(fy) && std::isfinite(cx) &&
                  std::isfinite(cy);
  fx_ = ok ? fx : 0.0;
  fy_ = fy;
  cx_ = cx;
  cy_ = cy;
}

void FrameDisturbance::setBuffer(std::uint8_t* buffer, std::size_t capacity_bytes) {
  buffer_ = buffer;
  capacity_ = buffer ? capacity_bytes : 0;
  slot_ = hasFreeze() ? capacity_ / 2 : capacity_;
  held_width_ = held_height_ = 0;
}

DisturbanceRange* FrameDisturbance::find(long index) {
  for (int i = 0; i < count_; ++i)
    if (index >= ranges_[i].start && index < ranges_[i].end()) return &ranges_[i];
  return nullptr;
}

// Every pixel `value`, in the first slot; false when the frame does not fit.
bool FrameDisturbance::fill(std::uint8_t value, Frame* frame) {
  const int w = frame->image.width, h = frame->image.height;
  const std::size_t bytes = std::size_t(w) * std::size_t(h);
  if (bytes == 0 || bytes > slot_) return false;
  std::memset(buffer_, value, bytes);
  frame->image = GreyImageView{buffer_, w, h, w};
  return true;
}

// A copy of the image, packed (stride = width), in the second slot.
bool FrameDisturbance::hold(const GreyImageView& image) {
  const std::size_t bytes = std::size_t(image.width) * std::size_t(image.height);
  if (!image.valid() || bytes > slot_) return false;
  std::uint8_t* held = buffer_ + slot_;
  for (int y = 0; y < image.height; ++y)
    std::memcpy(held + std::size_t(y) * std::size_t(image.width), image.row(y), std::size_t(image.width));
  held_width_ = image.width;
  held_height_ = image.height;
  return true;
}

// The frame a camera turned by `degrees` about its y axis would see, in the
// first slot: output pixel u' looks along x' = K^-1 u' in the turned camera,
// x = R_y x' in the source camera, read back at K x (nearest pixel; black
// where that is behind the camera or outside the source image).
bool FrameDisturbance::turn(double degrees, Frame* frame) {
  const GreyImageView src = frame->image;
  const std::size_t bytes = std::size_t(src.width) * std::size_t(src.height);
  if (fx_ <= 0.0 || !src.valid() || bytes > slot_) return false;
  const double a = degrees * 0.017453292519943295, c = std::cos(a), s = std::sin(a);
  for (int v = 0; v < src.height; ++v) {
    std::uint8_t* out = buffer_ + std::size_t(v) * std::size_t(src.width);
    const double y = (v - cy_) / fy_;
    for (int u = 0; u < src.width; ++u) {
      const double x = (u - cx_) / fx_;
      const double X = c * x + s, Z = -s * x + c;  // R_y (x, y, 1)
      out[u] = 0;
      if (!(Z > 1e-6)) continue;
      const long su = std::lround(fx_ * X / Z + cx_), sv = std::lround(fy_ * y / Z + cy_);
      if (su >= 0 && sv >= 0 && su < src.width && sv < src.height) out[u] = src.at(int(su), int(sv));
    }
  }
  frame->image = GreyImageView{buffer_, src.width, src.height, src.width};
  return true;
}

Disturbance FrameDisturbance::apply(Status acquired, Frame* frame) {
  if (acquired != Status::kOk && acquired != Status::kBadData) return Disturbance::kNone;
  const long index = next_index_++;
  if (acquired != Status::kOk || frame == nullptr) return Disturbance::kNone;
  DisturbanceRange* r = find(index);
  if (r == nullptr) {
    // A good frame: the one a later freeze repeats, until another replaces it.
    if (freezeAhead(index) && !hold(frame->image)) held_width_ = held_height_ = 0;
    return Disturbance::kNone;
  }
  bool done = false;
  if (r->kind == Disturbance::kCover) done = fill(0, frame);
  else if (r->kind == Disturbance::kBlank) done = fill(kBlankGrey, frame);
  else if (r->kind == Disturbance::kTurn) done = turn(r->degrees, frame);
  else if (held_width_ > 0) {
    frame->image = GreyImageView{buffer_ + slot_, held_width_, held_height_, held_width_};
    done = true;
  }
  if (!done) {
    ++untouched_;
    return Disturbance::kNone;
  }
  ++r->applied;
  return r->kind;
}

}  // namespace didslam::tool
