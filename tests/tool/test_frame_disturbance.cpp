// The scenario filter of `didslam run` (examples/tool/frame_disturbance.hpp):
// black, frozen and blank frames on exactly the frames of their ranges, the
// frames elsewhere untouched (same pixels, same buffer), time stamps and
// sequence numbers never changed, bad ranges refused, and the warp of a
// turned camera.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "frame_disturbance.hpp"

using namespace didslam;
using namespace didslam::tool;

namespace {

constexpr int kW = 7, kH = 5, kStride = 9;  // a padded source buffer

// The source's frame k: every pixel a function of k and the position, so no
// two frames are alike and none is uniform.
void render(int k, std::uint8_t* pixels) {
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kStride; ++x) pixels[y * kStride + x] = std::uint8_t(1 + (k * 31 + x * 7 + y * 13) % 250);
}

bool uniform(const GreyImageView& im, std::uint8_t value) {
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      if (im.at(x, y) != value) return false;
  return true;
}

bool same(const GreyImageView& a, const GreyImageView& b) {
  if (a.width != b.width || a.height != b.height) return false;
  for (int y = 0; y < a.height; ++y)
    if (std::memcmp(a.row(y), b.row(y), std::size_t(a.width)) != 0) return false;
  return true;
}

}  // namespace

TEST_CASE("frame disturbance: black, frozen and blank on exactly their frames, time stamps kept") {
  FrameDisturbance d;
  REQUIRE(d.add(Disturbance::kCover, 3, 2) == Status::kOk);   // 3, 4
  REQUIRE(d.add(Disturbance::kFreeze, 5, 3) == Status::kOk);  // 5, 6, 7: adjacent is fine
  REQUIRE(d.add(Disturbance::kBlank, 10, 1) == Status::kOk);  // 10
  REQUIRE(d.add(Disturbance::kFreeze, 13, 2) == Status::kOk); // 13, 14 (after a bad frame 12)
  std::vector<std::uint8_t> buffer(d.bufferBytes(kW, kH));
  CHECK(buffer.size() == std::size_t(2 * kW * kH));  // one output image, one held
  d.setBuffer(buffer.data(), buffer.size());
  std::uint8_t source[kStride * kH], previous[kStride * kH];
  const GreyImageView previous_view{previous, kW, kH, kStride};
  for (int k = 0; k < 17; ++k) {
    const Status acquired = k == 12 ? Status::kBadData : Status::kOk;
    if (k == 8) {  // a timeout is no frame: the index does not move
      CHECK(d.apply(Status::kTimeout, nullptr) == Disturbance::kNone);
      CHECK(d.nextIndex() == 8);
    }
    std::memcpy(previous, source, sizeof source);
    render(k, source);
    Frame f;
    f.image = GreyImageView{source, kW, kH, kStride};
    f.timestamp_ns = 1000 + 66 * k;
    f.sequence = std::uint32_t(40 + k);
    const Frame original = f;
    const Disturbance got = d.apply(acquired, acquired == Status::kOk ? &f : nullptr);
    CAPTURE(k);
    CHECK(f.timestamp_ns == original.timestamp_ns);
    CHECK(f.sequence == original.sequence);
    CHECK(f.image.width == kW);
    CHECK(f.image.height == kH);
    if (k == 3 || k == 4) {
      CHECK(got == Disturbance::kCover);
      CHECK(uniform(f.image, 0));
    } else if (k >= 5 && k <= 7) {
      CHECK(got == Disturbance::kFreeze);
      render(2, previous);  // the last good frame before 5 is 2 (3 and 4 were covered)
      CHECK(same(f.image, previous_view));
    } else if (k == 10) {
      CHECK(got == Disturbance::kBlank);
      CHECK(uniform(f.image, FrameDisturbance::kBlankGrey));
    } else if (k == 13 || k == 14) {
      CHECK(got == Disturbance::kFreeze);
      render(11, previous);  // 12 was corrupt: 11 is the last good one
      CHECK(same(f.image, previous_view));
    } else {
      CHECK(got == Disturbance::kNone);
      CHECK(f.image.data == source);  // untouched: the source's own buffer
      CHECK(f.image.stride == kStride);
    }
  }
  CHECK(d.nextIndex() == 17);
  CHECK(d.untouched() == 0);
  const long want[4] = {2, 3, 1, 2};
  for (int i = 0; i < d.rangeCount(); ++i) CHECK(d.range(i).applied == want[i]);
}

TEST_CASE("frame disturbance: bad and overlapping ranges are refused, frames too large pass untouched") {
  FrameDisturbance d;
  CHECK(d.bufferBytes(kW, kH) == 0);  // nothing to do, no buffer
  CHECK(d.add(Disturbance::kCover, 0, 5) == Status::kInvalidArgument);  // frame 0: the metric start
  CHECK(d.add(Disturbance::kCover, 4, 0) == Status::kInvalidArgument);
  CHECK(d.add(Disturbance::kNone, 4, 2) == Status::kInvalidArgument);
  REQUIRE(d.add(Disturbance::kBlank, 10, 5) == Status::kOk);  // 10..14
  CHECK(d.add(Disturbance::kCover, 14, 3) == Status::kInvalidArgument);
  CHECK(d.add(Disturbance::kFreeze, 8, 3) == Status::kInvalidArgument);
  REQUIRE(d.overlapping(8, 3) != nullptr);
  CHECK(d.overlapping(8, 3)->kind == Disturbance::kBlank);
  CHECK(d.overlapping(15, 3) == nullptr);
  CHECK(d.overlapping(5, 5) == nullptr);
  CHECK(d.bufferBytes(kW, kH) == std::size_t(kW * kH));  // no freeze: one image
  for (long s = 20; d.rangeCount() < FrameDisturbance::kMaxRanges; s += 2)
    REQUIRE(d.add(Disturbance::kCover, s, 1) == Status::kOk);
  CHECK(d.add(Disturbance::kCover, 1000, 1) == Status::kCapacityExceeded);

  FrameDisturbance small;
  REQUIRE(small.add(Disturbance::kCover, 1, 1) == Status::kOk);
  std::uint8_t buffer[kW * kH - 1];
  small.setBuffer(buffer, sizeof buffer);
  std::uint8_t source[kStride * kH];
  render(0, source);
  Frame f;
  f.image = GreyImageView{source, kW, kH, kStride};
  CHECK(small.apply(Status::kOk, &f) == Disturbance::kNone);  // frame 0
  CHECK(small.apply(Status::kOk, &f) == Disturbance::kNone);  // frame 1: does not fit
  CHECK(f.image.data == source);
  CHECK(small.untouched() == 1);
  CHECK(small.range(0).applied == 0);
}

TEST_CASE("frame disturbance: a turn warps the frame as the pinhole homography of a pan") {
  constexpr int w = 64, h = 32;
  static std::uint8_t source[w * h];
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) source[y * w + x] = std::uint8_t(1 + x + 64 * (y % 3));  // never 0
  const double fx = 50.0, cx = 32.0, cy = 16.0;
  const double deg = std::atan(10.0 / fx) * 180.0 / 3.141592653589793;  // the centre sees 10 px right
  FrameDisturbance d;
  REQUIRE(d.add(Disturbance::kTurn, 1, 1, 0.0) == Status::kOk);
  REQUIRE(d.add(Disturbance::kTurn, 2, 1, deg) == Status::kOk);
  REQUIRE(d.add(Disturbance::kTurn, 3, 1, -deg) == Status::kOk);
  CHECK(d.add(Disturbance::kTurn, 9, 1, 181.0) == Status::kInvalidArgument);
  std::vector<std::uint8_t> buffer(d.bufferBytes(w, h));
  d.setBuffer(buffer.data(), buffer.size());
  Frame f;
  f.image = GreyImageView{source, w, h, w};
  CHECK(d.apply(Status::kOk, &f) == Disturbance::kNone);  // frame 0
  // Without the pinhole a turn cannot be drawn: frame 1 passes untouched.
  f.timestamp_ns = 7;
  CHECK(d.apply(Status::kOk, &f) == Disturbance::kNone);
  CHECK(d.untouched() == 1);
  d.setPinhole(fx, fx, cx, cy);
  for (int k = 2; k <= 3; ++k) {
    f.image = GreyImageView{source, w, h, w};
    f.timestamp_ns = 100 * k;
    CAPTURE(k);
    REQUIRE(d.apply(Status::kOk, &f) == Disturbance::kTurn);
    CHECK(f.timestamp_ns == 100 * k);
    CHECK(f.image.data != source);
    const int shift = k == 2 ? 10 : -10;
    CHECK(f.image.at(32, 16) == source[16 * w + 32 + shift]);  // the principal point's row
    // The far side shows what the source never saw: black.
    CHECK(f.image.at(k == 2 ? w - 1 : 0, 16) == 0);
    CHECK(f.image.at(k == 2 ? 0 : w - 1, 16) != 0);
  }
  // A turn of 0 is the identity.
  FrameDisturbance zero;
  REQUIRE(zero.add(Disturbance::kTurn, 1, 1, 0.0) == Status::kOk);
  std::vector<std::uint8_t> b0(zero.bufferBytes(w, h));
  zero.setBuffer(b0.data(), b0.size());
  zero.setPinhole(fx, fx, cx, cy);
  f.image = GreyImageView{source, w, h, w};
  zero.apply(Status::kOk, &f);
  REQUIRE(zero.apply(Status::kOk, &f) == Disturbance::kTurn);
  CHECK(same(f.image, GreyImageView{source, w, h, w}));
}
