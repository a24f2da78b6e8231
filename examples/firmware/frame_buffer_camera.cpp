// The frame-buffer port's state machine. The DMA hand-over is one flag pair
// (armed_, ready_): the interrupt only ever sets ready_ and clears armed_,
// the application only the reverse, so no lock is needed on a single core.
#include "frame_buffer_camera.hpp"

#include <cmath>

namespace didslam::firmware {

FrameBufferCamera::FrameBufferCamera(std::uint8_t* buffer, int width, int height, double fps)
    : buffer_(buffer), width_(width), height_(height), fps_(fps) {}

Status FrameBufferCamera::open() {
  if (state_ != State::kClosed) return Status::kBadState;
  if (buffer_ == nullptr || width_ <= 0 || height_ <= 0 || !(fps_ > 0.0) || !std::isfinite(fps_))
    return Status::kInvalidArgument;
  armed_ = false;
  ready_ = false;
  holding_ = false;
  sequence_ = 0;
  state_ = State::kOpen;
  return Status::kOk;
}

Status FrameBufferCamera::configure(const CameraRequest& request, CameraFormat* granted) {
  if (state_ != State::kOpen && state_ != State::kConfigured) return Status::kBadState;
  if (granted == nullptr || request.width < 0 || request.height < 0 || !(request.fps >= 0.0))
    return Status::kInvalidArgument;
  if ((request.width != 0 && request.width != width_) || (request.height != 0 && request.height != height_) ||
      (request.fps != 0.0 && request.fps != fps_))
    return Status::kUnsupportedFormat;
  granted->width = width_;
  granted->height = height_;
  granted->fps = fps_;
  state_ = State::kConfigured;
  return Status::kOk;
}

Status FrameBufferCamera::start() {
  if (state_ != State::kConfigured) return Status::kBadState;
  ready_ = false;
  holding_ = false;
  state_ = State::kStreaming;
  armed_ = true;
  return Status::kOk;
}

Status FrameBufferCamera::acquire(int timeout_ms, Frame* frame) {
  if (state_ != State::kStreaming || holding_) return Status::kBadState;
  if (frame == nullptr || timeout_ms < 0) return Status::kInvalidArgument;
  if (!ready_) return Status::kTimeout;
  ready_ = false;
  holding_ = true;
  frame->image = GreyImageView{buffer_, width_, rows_, width_};
  frame->timestamp_ns = timestamp_ns_;
  frame->sequence = sequence_++;
  return Status::kOk;
}

Status FrameBufferCamera::release() {
  if (state_ != State::kStreaming || !holding_) return Status::kBadState;
  holding_ = false;
  armed_ = true;  // the buffer is free again: the next transfer may start
  return Status::kOk;
}

Status FrameBufferCamera::stop() {
  if (state_ != State::kStreaming) return Status::kBadState;
  armed_ = false;
  ready_ = false;
  holding_ = false;
  state_ = State::kConfigured;
  return Status::kOk;
}

void FrameBufferCamera::close() {
  armed_ = false;
  ready_ = false;
  holding_ = false;
  state_ = State::kClosed;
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
