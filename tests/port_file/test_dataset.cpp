// Dataset layouts (dataset.hpp) detected on small generated folders, the
// FileSequence port over them (file_sequence.hpp: contract, bad frames
// skipped and counted, end of stream), and the real vamr_checkerboard data
// when it is present.
#include <doctest/doctest.h>

#include <didslam/file/dataset.hpp>
#include <didslam/file/file_sequence.hpp>
#include <didslam/file/reference_points_file.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "fixtures.hpp"

using namespace didslam;
using namespace didslam::file;
using didslam::test::TempDir;

namespace {

// A PGM frame whose first pixel carries its number.
bool writeFrame(const std::string& path, int w, int h, int number) {
  std::vector<std::uint8_t> s = test::pattern(w, h, 1, unsigned(number));
  s[0] = std::uint8_t(number);
  return test::writeBytes(path, test::encodePgm(w, h, 255, s));
}

Status openAndStart(FileSequence& seq, CameraFormat* granted) {
  Status s = seq.open();
  if (s == Status::kOk) s = seq.configure(CameraRequest{}, granted);
  if (s == Status::kOk) s = seq.start();
  return s;
}

const char* const kVamr = "/work/shared/data/vamr_checkerboard";

}  // namespace

TEST_CASE("plain folder: natural order, times from fps or times.txt, calibration.txt") {
  TempDir dir;
  REQUIRE(dir.ok());
  for (int i : {1, 2, 10, 9}) REQUIRE(writeFrame(dir / ("frame" + std::to_string(i) + ".pgm"), 8, 6, i));
  REQUIRE(test::writeText(dir / "notes.txt", "not a frame\n"));
  REQUIRE(test::writeText(dir / ".hidden.pgm", "ignored\n"));
  DatasetIndex index;
  std::string error;
  CHECK(openDataset(dir.path(), 0.0, &index, &error) == Status::kInvalidArgument);
  CHECK(error.find("a frame rate > 0 is needed") != std::string::npos);
  REQUIRE_MESSAGE(openDataset(dir.path() + "/", 20.0, &index, &error) == Status::kOk, error);
  CHECK(index.layout == DatasetLayout::kPlain);
  CHECK(std::string(toString(index.layout)) == "plain");
  REQUIRE(index.frame_paths.size() == 4);
  CHECK(index.frame_paths[0] == dir / "frame1.pgm");
  CHECK(index.frame_paths[2] == dir / "frame9.pgm");
  CHECK(index.frame_paths[3] == dir / "frame10.pgm");
  CHECK(index.times_from_fps);
  CHECK(index.frame_times_ns == std::vector<std::int64_t>{0, 50000000, 100000000, 150000000});
  CHECK(!index.has_calibration);

  REQUIRE(test::writeText(dir / "times.txt", "0.5\n0.6\n0.55\n0.7\n"));
  REQUIRE(test::writeText(dir / "calibration.txt", "8 6 5 5 4 3 0 0 0 0 0\n"));
  REQUIRE(openDataset(dir.path(), 0.0, &index, &error) == Status::kOk);
  CHECK(!index.times_from_fps);
  CHECK(index.has_calibration);
  CHECK(index.calibration.fx == 5.0);
  // Out of order: frame9's 0.55 s is before frame2's 0.6 s: dropped, counted.
  REQUIRE(index.frame_paths.size() == 3);
  CHECK(index.frame_paths[2] == dir / "frame10.pgm");
  CHECK(index.dropped_out_of_order == 1);
  CHECK(index.first_dropped.find(dir / "times.txt: time 3 (of frame9.pgm) is not after") == 0);

  // A bad calibration.txt is an error, not silently ignored.
  REQUIRE(test::writeText(dir / "calibration.txt", "8 6 5 5 4 3 0 0 0 0\n"));
  DatasetIndex keep;
  keep.root = "unchanged";
  CHECK(openDataset(dir.path(), 0.0, &keep, &error) == Status::kBadData);
  CHECK(error.find(dir / "calibration.txt:1:") == 0);
  CHECK(keep.root == "unchanged");
  // times.txt with more times than frames is an error.
  REQUIRE(test::writeText(dir / "calibration.txt", "8 6 5 5 4 3 0 0 0 0 0\n"));
  REQUIRE(test::writeText(dir / "times.txt", "0.5\n0.6\n0.7\n0.8\n0.9\n"));
  CHECK(openDataset(dir.path(), 0.0, &keep, &error) == Status::kBadData);
  CHECK(error.find(dir / "times.txt:5: more times than the 4 frames") == 0);
  CHECK(keep.root == "unchanged");
  // Fewer (a recording cut before its last time): the frames without a time
  // are left out, counted and noted.
  REQUIRE(test::writeText(dir / "times.txt", "0.5\n0.6\n"));
  REQUIRE(openDataset(dir.path(), 0.0, &index, &error) == Status::kOk);
  CHECK(index.frame_paths == std::vector<std::string>{dir / "frame1.pgm", dir / "frame2.pgm"});
  CHECK(index.frames_without_time == 2);
  REQUIRE(index.notes.size() == 1);
  CHECK(index.notes[0] == dir / "times.txt: 2 times for 4 frames: the last 2 left out (no time)");
}

TEST_CASE("missing folders and empty folders") {
  TempDir dir;
  REQUIRE(dir.ok());
  DatasetIndex index;
  std::string error;
  CHECK(openDataset(dir / "absent", 30.0, &index, &error) == Status::kNotFound);
  CHECK(error == dir / "absent: no such folder");
  REQUIRE(test::writeText(dir / "file", "x"));
  CHECK(openDataset(dir / "file", 30.0, &index, &error) == Status::kBadData);
  CHECK(error == dir / "file: is not a folder");
  CHECK(openDataset(dir.path(), 30.0, &index, &error) == Status::kNotFound);
  CHECK(error.find("no frames") != std::string::npos);
}

TEST_CASE("TUM layout: rgb.txt, groundtruth.txt, calibration.txt") {
  TempDir dir;
  REQUIRE(dir.ok());
  REQUIRE(test::makeDir(dir / "rgb"));
  REQUIRE(writeFrame(dir / "rgb/a.pgm", 8, 6, 1));
  REQUIRE(writeFrame(dir / "rgb/b.pgm", 8, 6, 2));
  REQUIRE(test::writeText(dir / "rgb.txt", "# color images\n1305031102.175304 rgb/a.pgm\n1305031102.211214 rgb/b.pgm\n"));
  REQUIRE(test::writeText(dir / "groundtruth.txt", "1305031102.1 1 2 3 0 0 0 1\n1305031102.2 1 2 3.5 0 0 0 1\n"));
  DatasetIndex index;
  std::string error;
  REQUIRE(openDataset(dir.path(), 0.0, &index, &error) == Status::kOk);
  CHECK(index.layout == DatasetLayout::kTum);
  REQUIRE(index.frame_paths.size() == 2);
  CHECK(index.frame_paths[1] == dir / "rgb/b.pgm");
  CHECK(index.frame_times_ns[0] == 1305031102175304000LL);
  REQUIRE(index.ground_truth.size() == 2);
  CHECK(index.ground_truth[1].T_WC.r_WC.z() == 3.5);
  CHECK(index.ground_truth_source == dir / "groundtruth.txt");
  CHECK(!index.has_calibration);
  // A broken ground truth fails the dataset with its line.
  REQUIRE(test::writeText(dir / "groundtruth.txt", "1305031102.1 1 2 3 0 0 0 1\n1305031102.0 1 2 3 0 0 0 1\n"));
  CHECK(openDataset(dir.path(), 0.0, &index, &error) == Status::kBadData);
  CHECK(error.find(dir / "groundtruth.txt:2: time") == 0);
}

TEST_CASE("EuRoC layout: data.csv, sensor.yaml, body ground truth turned into the camera's") {
  TempDir dir;
  REQUIRE(dir.ok());
  REQUIRE(test::makeDir(dir / "mav0"));
  REQUIRE(test::makeDir(dir / "mav0/cam0"));
  REQUIRE(test::makeDir(dir / "mav0/cam0/data"));
  REQUIRE(test::makeDir(dir / "mav0/state_groundtruth_estimate0"));
  REQUIRE(writeFrame(dir / "mav0/cam0/data/1000000000.pgm", 8, 6, 1));
  REQUIRE(writeFrame(dir / "mav0/cam0/data/1050000000.pgm", 8, 6, 2));
  REQUIRE(test::writeText(dir / "mav0/cam0/data.csv",
                          "#timestamp [ns],filename\n1000000000,1000000000.pgm\n1050000000,1050000000.pgm\n"));
  // T_BS: camera 0.1 m along body x, rotated 90 degrees about body z.
  REQUIRE(test::writeText(dir / "mav0/cam0/sensor.yaml",
                          "T_BS:\n  cols: 4\n  rows: 4\n  data: [0, -1, 0, 0.1,\n 1, 0, 0, 0,\n 0, 0, 1, 0,\n 0, 0, 0, 1]\n"
                          "resolution: [8, 6]\ncamera_model: pinhole\nintrinsics: [5, 5, 4, 3]\n"
                          "distortion_model: radial-tangential\ndistortion_coefficients: [0.1, 0, 0, 0]\n"));
  // Body at (1, 2, 3), rotated 90 degrees about world z: q = (cos 45, 0, 0, sin 45).
  REQUIRE(test::writeText(dir / "mav0/state_groundtruth_estimate0/data.csv",
                          "#timestamp, p, q\n1000000000,1,2,3,0.70710678,0,0,0.70710678,0,0,0\n"));
  DatasetIndex index;
  std::string error;
  REQUIRE(openDataset(dir.path(), 0.0, &index, &error) == Status::kOk);
  CHECK(index.layout == DatasetLayout::kEuroc);
  REQUIRE(index.frame_paths.size() == 2);
  CHECK(index.frame_paths[0] == dir / "mav0/cam0/data/1000000000.pgm");
  CHECK(index.frame_times_ns[1] == 1050000000);
  CHECK(index.has_calibration);
  CHECK(index.calibration.k1 == 0.1);
  REQUIRE(index.ground_truth.size() == 1);
  // r_WC = r_RS + R_RS r_BS = (1, 2, 3) + Rz(90) (0.1, 0, 0) = (1, 2.1, 3).
  const Pose<double>& T = index.ground_truth[0].T_WC;
  CHECK(T.r_WC.x() == doctest::Approx(1.0));
  CHECK(T.r_WC.y() == doctest::Approx(2.1));
  CHECK(T.r_WC.z() == doctest::Approx(3.0));
  // q_WC = Rz(90) * Rz(90) = Rz(180): (0, 0, 0, +-1).
  CHECK(std::abs(T.q_WC(3)) == doctest::Approx(1.0));
  CHECK(std::abs(T.q_WC(0)) == doctest::Approx(0.0));
  // The mav0 folder itself is accepted too.
  DatasetIndex inner;
  REQUIRE(openDataset(dir / "mav0", 0.0, &inner, &error) == Status::kOk);
  CHECK(inner.frame_paths == index.frame_paths);
}

TEST_CASE("FileSequence: the contract, bad frames skipped and counted, frames of another size, end of stream") {
  TempDir dir;
  REQUIRE(dir.ok());
  // 0 good, 1 missing, 2 corrupt, 3 other size, 4 good, 5 a folder, 6 good.
  REQUIRE(writeFrame(dir / "f0.pgm", 12, 9, 0));
  REQUIRE(test::writeBytes(dir / "f2.pgm", {'P', '5', '\n', '1', '2', ' ', '9', '\n', '2', '5', '5', '\n', 1, 2, 3}));
  REQUIRE(writeFrame(dir / "f3.pgm", 13, 9, 3));
  REQUIRE(writeFrame(dir / "f4.pgm", 12, 9, 4));
  REQUIRE(test::makeDir(dir / "f5.pgm"));
  REQUIRE(writeFrame(dir / "f6.pgm", 12, 9, 6));
  std::vector<std::string> paths;
  std::vector<std::int64_t> times;
  for (int i = 0; i < 7; ++i) {
    paths.push_back(dir / ("f" + std::to_string(i) + ".pgm"));
    times.push_back(1000 + i * 100);
  }
  FileSequence seq(paths, times);
  Frame frame;
  CameraFormat granted;
  CHECK(seq.acquire(0, &frame) == Status::kBadState);
  CHECK(seq.start() == Status::kBadState);
  REQUIRE(seq.open() == Status::kOk);
  CHECK(seq.open() == Status::kBadState);
  CHECK(seq.configure(CameraRequest{640, 480, 0.0}, &granted) == Status::kUnsupportedFormat);
  CHECK(seq.lastError().find("12x9") != std::string::npos);
  CHECK(seq.configure(CameraRequest{12, 9, 30.0}, &granted) == Status::kOk);
  CHECK(granted.width == 12);
  CHECK(granted.height == 9);
  CHECK(granted.fps == doctest::Approx(1e7));  // 100 ns apart
  CHECK(seq.release() == Status::kBadState);
  REQUIRE(seq.start() == Status::kOk);

  std::vector<int> delivered;
  std::vector<std::string> errors;
  Status s = Status::kOk;
  int calls = 0;
  while ((s = seq.acquire(10, &frame)) != Status::kEndOfStream && calls++ < 20) {
    if (s == Status::kOk) {
      CHECK(frame.image.width == 12);
      CHECK(frame.image.height == 9);
      CHECK(frame.image.stride == 12);
      CHECK(frame.timestamp_ns == 1000 + std::int64_t(frame.sequence) * 100);
      delivered.push_back(frame.image.at(0, 0));
      CHECK(seq.acquire(10, &frame) == Status::kBadState);  // one frame held at a time
      CHECK(seq.release() == Status::kOk);
    } else {
      CHECK(s == Status::kBadData);
      errors.push_back(seq.lastError());
    }
  }
  CHECK(s == Status::kEndOfStream);
  CHECK(seq.acquire(10, &frame) == Status::kEndOfStream);
  CHECK(delivered == std::vector<int>{0, 4, 6});
  CHECK(seq.badFrames() == 4);
  REQUIRE(errors.size() == 4);
  CHECK(errors[0].find(dir / "f1.pgm: no such file") == 0);
  CHECK(errors[1].find(dir / "f2.pgm: truncated") == 0);
  CHECK(errors[2] == dir / "f3.pgm: size 13x9 differs from the sequence's 12x9: frame skipped");
  CHECK(errors[3].find(dir / "f5.pgm: is a folder") == 0);
  CHECK(seq.stop() == Status::kOk);
  seq.close();
  // Reopened, it starts from the first frame again.
  REQUIRE(openAndStart(seq, &granted) == Status::kOk);
  REQUIRE(seq.acquire(0, &frame) == Status::kOk);
  CHECK(frame.sequence == 0);
  CHECK(frame.image.at(0, 0) == 0);
  CHECK(seq.release() == Status::kOk);
  // stop then start continues where it stopped.
  CHECK(seq.stop() == Status::kOk);
  CHECK(seq.start() == Status::kOk);
  CHECK(seq.acquire(0, &frame) == Status::kBadData);  // f1 missing
  CHECK(seq.nextFrame() == 2);
}

TEST_CASE("FileSequence: the first frame unreadable still opens at the next; none decodable fails open") {
  TempDir dir;
  REQUIRE(dir.ok());
  REQUIRE(writeFrame(dir / "b.pgm", 4, 4, 9));
  FileSequence seq({dir / "a.pgm", dir / "b.pgm"}, {1, 2});
  CameraFormat granted;
  REQUIRE(openAndStart(seq, &granted) == Status::kOk);
  CHECK(granted.width == 4);
  Frame frame;
  CHECK(seq.acquire(0, &frame) == Status::kBadData);
  CHECK(seq.acquire(0, &frame) == Status::kOk);
  CHECK(frame.image.at(0, 0) == 9);
  CHECK(seq.badFrames() == 1);

  FileSequence none({dir / "x.pgm", dir / "y.pgm"}, {1, 2});
  CHECK(none.open() == Status::kBadData);
  CHECK(none.lastError().find("open: none of the 2 frames could be decoded; the first: " + dir / "x.pgm") == 0);
  FileSequence empty(std::vector<std::string>{}, std::vector<std::int64_t>{});
  CHECK(empty.open() == Status::kNotFound);
}

TEST_CASE("vamr_checkerboard (real data): TUM layout, 736 JPEG frames 752x480, calibration, references, ground truth") {
  if (::access(kVamr, R_OK) != 0) {
    MESSAGE("skipped: " << kVamr << " is absent");
    return;
  }
  DatasetIndex index;
  std::string error;
  REQUIRE_MESSAGE(openDataset(kVamr, 0.0, &index, &error) == Status::kOk, error);
  CHECK(index.layout == DatasetLayout::kTum);
  CHECK(index.frame_paths.size() == 736);
  CHECK(index.dropped_out_of_order == 0);
  CHECK(index.ground_truth.size() == 736);
  REQUIRE(index.has_calibration);
  CHECK(index.calibration.fx == 420.506712);
  CHECK(index.calibration.width == 752);
  CHECK(index.calibration.height == 480);
  CHECK(index.calibration.k1 == -0.296609);
  std::vector<ReferencePoint<double>> refs;
  REQUIRE(readReferencePoints(std::string(kVamr) + "/reference_points.txt", &refs, &error) == Status::kOk);
  CHECK(refs.size() == 4);
  CHECK(refs[1].X_W.x() == 0.32);
  CHECK(refs[0].uv.x() == 248.848);
  if (!imageFormatAvailable(ImageFormat::kJpeg)) {
    MESSAGE("skipped the frames: this build has no JPEG decoder");
    return;
  }
  FileSequence seq(index);
  CameraFormat granted;
  REQUIRE_MESSAGE(openAndStart(seq, &granted) == Status::kOk, seq.lastError());
  CHECK(granted.width == 752);
  CHECK(granted.height == 480);
  CHECK(granted.fps == doctest::Approx(30.0).epsilon(0.001));
  // A few frames across the sequence (decoding all 736 takes seconds under qemu).
  Frame frame;
  int good = 0;
  for (int i = 0; i < 736; ++i) {
    const Status s = seq.acquire(0, &frame);
    REQUIRE_MESSAGE(s == Status::kOk, seq.lastError());
    if (i == 0) {
      CHECK(frame.timestamp_ns == 0);
      // The board is in view: bright and dark pixels both.
      int lo = 255, hi = 0;
      for (int y = 0; y < 480; y += 7)
        for (int x = 0; x < 752; x += 7) {
          lo = std::min(lo, int(frame.image.at(x, y)));
          hi = std::max(hi, int(frame.image.at(x, y)));
        }
      CHECK(hi - lo > 100);
    }
    if (i == 735) CHECK(frame.timestamp_ns == 24500000000LL);  // 735 / 30 s in rgb.txt
    ++good;
    REQUIRE(seq.release() == Status::kOk);
  }
  CHECK(good == 736);
  CHECK(seq.acquire(0, &frame) == Status::kEndOfStream);
  CHECK(seq.badFrames() == 0);
}
