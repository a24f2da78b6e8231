// The port contract's "ports allocate nothing per frame" for the file port:
// after the first frame, a sequence of same-sized PGM frames is read and
// decoded with no heap allocation at all (reused file, scratch and pixel
// buffers). PNG and JPEG are not covered: libpng and libjpeg allocate their
// decoder state per image, the exception the contract names.
#include <doctest/doctest.h>

#include <didslam/file/file_sequence.hpp>

#include <string>
#include <vector>

#include "fixtures.hpp"
#include "support/alloc_counter.hpp"

using namespace didslam;
using namespace didslam::file;

TEST_CASE("FileSequence over PGM frames allocates nothing per frame after the first") {
  test::TempDir dir;
  REQUIRE(dir.ok());
  std::vector<std::string> paths;
  std::vector<std::int64_t> times;
  constexpr int kFrames = 40;
  for (int i = 0; i < kFrames; ++i) {
    paths.push_back(dir / ("f" + std::to_string(i) + ".pgm"));
    times.push_back(i * 33333333LL);
    // Alternate maxval 255 (copied) and 200 (scaled through the scratch buffer).
    REQUIRE(test::writeBytes(paths.back(), test::encodePgm(64, 48, i % 2 ? 200 : 255,
                                                           std::vector<std::uint8_t>(64 * 48, std::uint8_t(i)))));
  }
  FileSequence seq(paths, times);
  CameraFormat granted;
  // Control: the first decode does allocate (file, pixel buffers), so the
  // counter sees this code's allocations.
  const unsigned long at_open = test::allocationCount();
  REQUIRE(seq.open() == Status::kOk);
  CHECK(test::allocationCount() - at_open > 0);
  REQUIRE(seq.configure(CameraRequest{}, &granted) == Status::kOk);
  REQUIRE(seq.start() == Status::kOk);
  Frame frame;
  // The first two frames size the buffers (copy and scaled paths).
  for (int i = 0; i < 2; ++i) {
    REQUIRE(seq.acquire(0, &frame) == Status::kOk);
    REQUIRE(seq.release() == Status::kOk);
  }
  const unsigned long before = test::allocationCount();
  int delivered = 0;
  unsigned checksum = 0;
  for (int i = 2; i < kFrames; ++i) {
    if (seq.acquire(0, &frame) != Status::kOk) break;
    checksum += frame.image.at(10, 10);
    ++delivered;
    if (seq.release() != Status::kOk) break;
  }
  const unsigned long allocations = test::allocationCount() - before;
  CHECK(delivered == kFrames - 2);
  CHECK(allocations == 0);
  CHECK(checksum > 0);
  MESSAGE(delivered << " frames, " << allocations << " allocations");
}
