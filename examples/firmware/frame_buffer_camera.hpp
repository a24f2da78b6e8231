// FrameBufferCamera: the CameraPort of a microcontroller camera interface
// (a DCMI-style parallel port) whose DMA channel writes each frame into one
// statically allocated frame buffer (SPEC §12, STYLE 2).
//
// Two sides. The driver side is what the DMA transfer-complete interrupt
// calls: dmaTarget() says where the next transfer may write, and
// transferComplete() hands the finished transfer over. The application side
// is the CameraPort contract. In this example the "DMA" is the renderer
// (simulated_camera_dma.hpp); on a board it would be the DMA controller.
#pragma once

#include <cstdint>

#include <didslam/camera_port.hpp>
#include <didslam/image.hpp>

namespace didslam::firmware {

/// The call order and its statuses are CameraPort's (camera_port.hpp); this
/// port's hooks add:
/// - The sensor mode is fixed: configure() grants the buffer's width, height
///   and fps; a request for anything else (0 means "the default") is
///   kUnsupportedFormat.
/// - start() arms the DMA: dmaTarget() is the whole buffer. Each
///   transferComplete() disarms it until the application release()s the frame,
///   so the DMA never overwrites a frame the engine is reading.
/// - acquire(): kOk with the finished transfer, kTimeout when none has
///   finished (this example's DMA is synchronous, so acquire does not wait;
///   a board would sleep until the interrupt or the timeout). A short
///   transfer (rows < height: FIFO overrun, lost sync) is handed out as it
///   arrived, rows high: the engine checks every frame against its
///   calibration and refuses it with kBadData, which the application reports
///   with the rest of that frame's result.
/// - Time stamps are the driver's (start of exposure); sequence counts
///   transfers from 0 since open().
class FrameBufferCamera final : public CameraPort {
 public:
  /// Keeps the buffer (width * height bytes, row-major, stride = width),
  /// which must outlive the camera. Validation happens in open().
  FrameBufferCamera(std::uint8_t* buffer, int width, int height, double fps);
  ~FrameBufferCamera() = default;

  // ---- Driver side (the DMA interrupt) ----

  /// Where the DMA may write now: the whole buffer while armed, an invalid
  /// (null) view otherwise.
  MutableGreyImageView dmaTarget() const;
  /// The transfer into dmaTarget() is finished after `rows` complete rows
  /// (0..height) of a frame exposed at `timestamp_ns`. kBadState when the DMA
  /// was not armed, kInvalidArgument for rows out of range.
  Status transferComplete(int rows, std::int64_t timestamp_ns);

 private:
  Status doOpen() override;
  Status doConfigure(const CameraRequest& request, CameraFormat* granted) override;
  Status doStart() override;
  Status doAcquire(int timeout_ms, Frame* frame) override;
  Status doRelease() override;
  Status doStop() override;
  void doClose() override;

  std::uint8_t* buffer_;
  int width_;
  int height_;
  double fps_;
  // Written by the interrupt, read by the application: volatile, so the
  // compiler neither caches nor reorders them across the two sides.
  volatile bool armed_ = false;
  volatile bool ready_ = false;
  volatile int rows_ = 0;
  volatile std::int64_t timestamp_ns_ = 0;
  std::uint32_t sequence_ = 0;  ///< of the next finished transfer
};

}  // namespace didslam::firmware
