// The simulated sensor + DMA: the synthetic camera renders, the "transfer"
// is the hand-over to the frame-buffer port.
#include "simulated_camera_dma.hpp"

#include <cstring>

namespace didslam::firmware {

SimulatedCameraDma::SimulatedCameraDma(const sim::SyntheticCameraConfig& config, std::uint8_t* buffer,
                                       std::size_t capacity_bytes)
    : sensor_(config, buffer, capacity_bytes), buffer_(buffer) {}

Status SimulatedCameraDma::open() {
  Status s = sensor_.open();
  if (s != Status::kOk) return s;
  CameraRequest request;  // all 0: the configured size and rate
  CameraFormat granted;
  s = sensor_.configure(request, &granted);
  if (s != Status::kOk) return s;
  return sensor_.start();
}

Status SimulatedCameraDma::deliver(FrameBufferCamera& camera, DmaFault fault) {
  const MutableGreyImageView target = camera.dmaTarget();
  if (!target.valid() || target.data != buffer_) return Status::kBadState;
  Frame rendered;
  // Renders into buffer_, which is the DMA target.
  const Status s = sensor_.acquire(0, &rendered);
  if (s != Status::kOk) return s;
  static_cast<void>(sensor_.release());
  if (rendered.image.width != target.width || rendered.image.height != target.height) return Status::kBadState;
  int rows = target.height;
  if (fault == DmaFault::kShortTransfer) rows = target.height / 2;
  if (fault == DmaFault::kBlackFrame)
    std::memset(target.data, 0, static_cast<std::size_t>(target.stride) * static_cast<std::size_t>(target.height));
  return camera.transferComplete(rows, rendered.timestamp_ns);
}

}  // namespace didslam::firmware
