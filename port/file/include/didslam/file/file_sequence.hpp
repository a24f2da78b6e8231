// FileSequence: a recorded dataset behind the CameraPort contract
// (camera_port.hpp, SPEC §12).
//
// Frames are decoded one at a time on acquire (ImageDecoder with reused
// buffers: a sequence of one frame size allocates nothing of its own after
// the first frame; libpng/libjpeg allocate their state per image). The frame
// time is the index's time in nanoseconds; Frame::sequence is the frame's
// position in the index.
//
// The call order is CameraPort's (camera_port.hpp); the hooks below add what
// is particular to files. Statuses beyond the contract's:
// - open(): kNotFound when the index has no frames; it decodes frames until
//   one succeeds, to learn the sequence's size (the size every frame must
//   have); kBadData (or kUnsupportedFormat, e.g. PNG in a build without
//   libpng) when none can be decoded. Decoding there counts no bad frame.
// - configure(): the dataset's own size is the only one; a request of
//   another non-zero width/height is kUnsupportedFormat. granted->fps is the
//   index's mean rate. request.fps is ignored (frames come as fast as they
//   are acquired; their times are the recorded ones).
// - acquire(): never waits (timeout_ms is only checked, >= 0). A frame that cannot be
//   read or decoded, or whose size differs from the sequence's, gives
//   kBadData: it is skipped, counted (badFrames()), lastError() says why
//   ("path: reason"), and the next acquire continues with the next frame.
//   kEndOfStream after the last frame (and, by the contract, on every
//   acquire after that until close()).
// - start() after stop() continues where the sequence stopped; close() then
//   open() starts it from the first frame again.
// - lastError() is not touched by a call CameraPort refuses (kBadState,
//   kInvalidArgument); lastRefusal() says why it was refused.
#pragma once

#include <didslam/camera_port.hpp>
#include <didslam/file/dataset.hpp>
#include <didslam/file/image_decoder.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace didslam::file {

class FileSequence final : public CameraPort {
 public:
  /// Copies the frame paths and times of `index` (the index may go away).
  explicit FileSequence(const DatasetIndex& index);
  /// The same from frame paths and their times in ns (equal sizes).
  FileSequence(std::vector<std::string> paths, std::vector<std::int64_t> times_ns);
  ~FileSequence() = default;

  /// Frames skipped as bad since open().
  int badFrames() const { return bad_frames_; }
  /// The last error, one line ("path: reason"); empty when there was none.
  std::string lastError() const { return last_error_; }
  /// Frames in the index.
  int frameCount() const { return int(paths_.size()); }
  /// The index of the next frame acquire() will try.
  int nextFrame() const { return int(next_); }
  /// The decoder, e.g. to lower its pixel limit.
  ImageDecoder& decoder() { return decoder_; }

 private:
  Status doOpen() override;
  Status doConfigure(const CameraRequest& request, CameraFormat* granted) override;
  Status doStart() override;
  Status doAcquire(int timeout_ms, Frame* frame) override;
  Status doRelease() override;
  Status doStop() override;
  void doClose() override;

  Status fail(Status s, std::string message);

  std::vector<std::string> paths_;
  std::vector<std::int64_t> times_ns_;
  ImageDecoder decoder_;
  GreyImage image_;
  std::string error_scratch_;
  std::string last_error_;
  std::size_t next_ = 0;
  std::size_t decoded_index_ = SIZE_MAX;  // the frame image_ holds, if any
  int width_ = 0;
  int height_ = 0;
  int bad_frames_ = 0;
};

}  // namespace didslam::file
