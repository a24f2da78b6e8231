// The frame-buffer port's hooks (CameraPort keeps the call order). The DMA
// hand-over is one flag pair (armed_, ready_): the interrupt only ever sets
// ready_ and clears armed_, the application only the reverse, so no lock is
// needed on a single core.
#include "frame_buffer_camera.hpp"

#include <cmath>

namespace didslam::firmware {

FrameBufferCamera::FrameBufferCamera(std::uint8_t* buffer, int width, int height, double fps)
    : buffer_(buffer), width_(width), height_(height), fps_(fps) {}

Status FrameBufferCamera::doOpen() {
  if (buffer_ == nullptr || width_ <= 0 || height_ <= 0 || !(fps_ > 0.0) || !std::isfinite(fps_))
    return Status::kInvalidArgument;
  armed_ = false;
  ready_ = false;
  sequence_ = 0;
  return Status::kOk;
}

Status FrameBufferCamera::doConfigure(const CameraRequest& request, CameraFormat* granted) {
  if ((request.width != 0 && request.width != width_) || (request.height != 0 && request.height != height_) ||
      (request.fps != 0.0 && request.fps != fps_))
    return Status::kUnsupportedFormat;
  granted->width = width_;
  granted->height = height_;
  granted->fps = fps_;
  return Status::kOk;
}

Status FrameBufferCamera::doStart() {
  ready_ = false;
  armed_ = true;
  return Status::kOk;
}

Status FrameBufferCamera::doAcquire(int /*timeout_ms: this DMA is synchronous*/, Frame* frame) {
  if (!ready_) return Status::kTimeout;
  ready_ = false;
  frame->image = GreyImageView{buffer_, width_, rows_, width_};
  frame->timestamp_ns = timestamp_ns_;
  frame->sequence = sequence_++;
  return Status::kOk;
}

Status FrameBufferCamera::doRelease() {
  armed_ = true;  // the buffer is free again: the next transfer may start
  return Status::kOk;
}

Status FrameBufferCamera::doStop() {
  armed_ = false;
  ready_ = false;
  return Status::kOk;
}

void FrameBufferCamera::doClose() {
  armed_ = false;
  ready_ = false;
}

MutableGreyImageView FrameBufferCamera::dmaTarget() const {
  if (!armed_) return MutableGreyImageView{};
  return MutableGreyImageView{buffer_, width_, height_, width_};
}

Status FrameBufferCamera::transferComplete(int rows, std::int64_t timestamp_ns) {
  if (!armed_) return Status::kBadState;
  if (rows < 0 || rows > height_) return Status::kInvalidArgument;
  rows_ = rows;
  timestamp_ns_ = timestamp_ns;
  armed_ = false;
  ready_ = true;
  return Status::kOk;
}

}  // namespace didslam::firmware
