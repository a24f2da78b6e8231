// SimulatedCameraDma: stands in for the image sensor and its DMA channel.
// Each deliver() renders the next frame of the synthetic sequence (the
// simulation port, didslam::sim::SyntheticCamera) straight into the frame
// buffer the FrameBufferCamera has armed, then signals the end of the
// transfer as the DMA interrupt would. It can also deliver the two faults a
// real camera interface produces: a short transfer and a black frame.
#pragma once

#include <cstddef>
#include <cstdint>

#include <didslam/sim/synthetic_camera.hpp>

#include "frame_buffer_camera.hpp"

namespace didslam::firmware {

enum class DmaFault : std::uint8_t {
  kNone,
  kShortTransfer,  ///< only the top half of the rows arrives (FIFO overrun)
  kBlackFrame,     ///< every pixel 0 (lens covered, exposure lost)
};

/// Renders into the same buffer the FrameBufferCamera hands to the DMA, so
/// the firmware needs no second frame buffer. The sensor's frame k is the
/// synthetic camera's frame k: same time stamp, same ground truth.
class SimulatedCameraDma {
 public:
  /// `buffer` must be the FrameBufferCamera's buffer (checked by deliver()).
  SimulatedCameraDma(const sim::SyntheticCameraConfig& config, std::uint8_t* buffer,
                     std::size_t capacity_bytes);

  /// Opens, configures and starts the synthetic camera; its statuses.
  Status open();
  /// Renders the next frame into camera.dmaTarget() (then applies `fault`)
  /// and calls camera.transferComplete(). kEndOfStream after the last frame,
  /// kBadState when the camera's DMA is not armed or its buffer is not this
  /// one's, kBadData when the frame could not be rendered.
  Status deliver(FrameBufferCamera& camera, DmaFault fault);

  /// The simulation behind the sensor: intrinsics, reference points, ground truth.
  const sim::SyntheticCamera& sensor() const { return sensor_; }

 private:
  sim::SyntheticCamera sensor_;
  std::uint8_t* buffer_;
};

}  // namespace didslam::firmware
