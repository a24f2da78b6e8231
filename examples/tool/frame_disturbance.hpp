// FrameDisturbance: scenarios that break tracking, applied to the frames of
// any source (the synthetic camera, a dataset, a live camera) between the
// port and the engine — `didslam run --cover / --freeze / --blank`, and
// `--shake` on a dataset or camera (an image warp; the synthetic sequence
// turns its trajectory instead).
//
// It is application code (the tool's), not a port: a per-frame filter the
// run's frame source calls after each acquire, so the port's life cycle is
// untouched. No heap: the ranges live in a fixed array and the pixels it
// hands out are written into a buffer the caller owns, sized once at setup
// (bufferBytes()). Per frame it costs at most one fill or one copy of the
// image.
//
// Frame indices are those of frames.csv's `frame` column: every frame the
// source delivered or reported corrupt (kOk or kBadData) counts, from 0, the
// frame of the metric start. A range therefore starts at 1 or later.
#pragma once

#include <cstddef>
#include <cstdint>

#include <didslam/image.hpp>
#include <didslam/status.hpp>

namespace didslam::tool {

enum class Disturbance : std::uint8_t {
  kNone,
  kCover,   ///< lens covered: every pixel 0 (black)
  kFreeze,  ///< the last good image (delivered, undisturbed) before the range, repeated
  kBlank,   ///< turned to a textureless wall: every pixel kBlankGrey
  kTurn,    ///< the image warped as a camera panned by `degrees` (see setPinhole)
};

const char* toString(Disturbance d);

/// One disturbance over frames [start, start + frames).
struct DisturbanceRange {
  Disturbance kind = Disturbance::kNone;
  long start = 0;    ///< first frame index, >= 1
  long frames = 0;   ///< >= 1
  long applied = 0;  ///< frames of the range actually disturbed so far
  double degrees = 0.0;  ///< kTurn: the pan about the camera's y axis, + to the right
  long end() const { return start + frames; }
};

class FrameDisturbance {
 public:
  static constexpr int kMaxRanges = 16;
  static constexpr std::uint8_t kBlankGrey = 128;

  /// Adds a range. kInvalidArgument: kind kNone, start < 1, frames < 1, or
  /// it overlaps a range already added (one disturbance a frame, so what a
  /// frame shows is never ambiguous; overlapping() names it);
  /// kCapacityExceeded: kMaxRanges ranges already. Adjacent ranges are fine.
  Status add(Disturbance kind, long start, long frames, double degrees = 0.0);
  int rangeCount() const { return count_; }
  const DisturbanceRange& range(int i) const { return ranges_[i]; }
  /// The first range that overlaps [start, start + frames), or null.
  const DisturbanceRange* overlapping(long start, long frames) const;

  /// Bytes the buffer needs for frames up to width x height: one image for
  /// the cover and blank frames, one more for the held image of a freeze.
  std::size_t bufferBytes(int width, int height) const;
  /// The pinhole part of the calibration, for kTurn: a pure rotation R of the
  /// camera moves the image by the homography K R^-1 K^-1 whatever the depth,
  /// so a turned frame is exact but for the lens distortion (ignored) and
  /// the part the source never saw (black). Without it kTurn frames pass
  /// untouched.
  void setPinhole(double fx, double fy, double cx, double cy);
  /// The caller's buffer (it outlives this object), after the last add();
  /// frames larger than it allows pass through untouched (untouched()).
  void setBuffer(std::uint8_t* buffer, std::size_t capacity_bytes);

  /// Called after every acquire of the source, in order, with its status:
  /// kOk and kBadData advance the frame index (any other status does not: a
  /// timeout is no frame). On a kOk frame inside a range the image is
  /// replaced — same size, stride = width; time stamp and sequence are
  /// untouched — and the kind is returned; else the frame is left as it is
  /// and kNone returned. A freeze with no held image (every frame before it
  /// was corrupt) leaves the frame untouched.
  Disturbance apply(Status acquired, Frame* frame);
  /// The index the next frame will have.
  long nextIndex() const { return next_index_; }
  /// Frames inside a range that were left untouched (too large for the
  /// buffer, or a freeze with nothing held).
  long untouched() const { return untouched_; }

 private:
  DisturbanceRange* find(long index);
  bool hasFreeze() const;
  bool freezeAhead(long index) const;
  bool fill(std::uint8_t value, Frame* frame);
  bool hold(const GreyImageView& image);
  bool turn(double degrees, Frame* frame);

  DisturbanceRange ranges_[kMaxRanges];
  int count_ = 0;
  std::uint8_t* buffer_ = nullptr;
  std::size_t capacity_ = 0;
  long next_index_ = 0;
  long untouched_ = 0;
  std::size_t slot_ = 0;  // bytes of each image in the buffer
  // The image held for a freeze, in the buffer's second slot; 0 x 0: none.
  int held_width_ = 0, held_height_ = 0;
  double fx_ = 0.0, fy_ = 0.0, cx_ = 0.0, cy_ = 0.0;  // setPinhole; fx_ 0: none
};

}  // namespace didslam::tool
