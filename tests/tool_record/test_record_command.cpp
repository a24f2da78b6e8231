// didslam record through the fake V4L2 device: the frames and times it
// writes (pixel by pixel, one time a frame, increasing), the file port
// reading the folder back, a camera lost and replugged mid-recording, and
// bad usage / missing / busy cameras with their exit statuses and messages.
#include <doctest/doctest.h>

#include <linux/videodev2.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "fake_v4l2_device.hpp"

#if DIDSLAM_TEST_HAS_FILE_PORT
#include <didslam/file/dataset.hpp>
#endif

int recordCommand(int argc, char** argv);  // until commands.hpp declares it

using namespace didslam::test;
namespace fs = std::filesystem;

namespace {

const char* kFake = "/dev/didslam-fake-video0";

FakeCameraSpec yuyvCamera() {
  FakeCameraSpec s;
  s.formats[0] = FakeFormat{V4L2_PIX_FMT_YUYV, {{320, 240}, {160, 120}}, 2};
  s.format_count = 1;
  return s;
}

// A fresh, empty folder under the system's temporary one.
std::string freshDir(const char* name) {
  const fs::path p = fs::temp_directory_path() / ("didslam_record_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(p);
  return p.string();
}

// Runs recordCommand with these arguments; stderr is captured into *err.
int record(std::vector<std::string> args, std::string* err = nullptr) {
  args.insert(args.begin(), "record");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stderr);
  const std::string err_path = fs::temp_directory_path() / ("didslam_record_err_" + std::to_string(getpid()));
  std::FILE* capture = std::fopen(err_path.c_str(), "w+");
  const int saved = dup(fileno(stderr));
  dup2(fileno(capture), fileno(stderr));
  const int status = recordCommand(int(argv.size() - 1), argv.data());
  std::fflush(stderr);
  dup2(saved, fileno(stderr));
  close(saved);
  std::fclose(capture);
  std::ifstream in(err_path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::remove(err_path);
  if (err != nullptr) *err = text;
  return status;
}

bool contains(const std::string& s, const char* part) { return s.find(part) != std::string::npos; }

// Reads a binary PGM; false when it is not one.
bool readPgm(const std::string& path, int* w, int* h, std::vector<unsigned char>* pixels) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  int maxval = 0;
  if (!(in >> magic >> *w >> *h >> maxval) || magic != "P5" || maxval != 255) return false;
  in.get();  // the one whitespace byte after the header
  pixels->resize(std::size_t(*w) * std::size_t(*h));
  in.read(reinterpret_cast<char*>(pixels->data()), std::streamsize(pixels->size()));
  return in.gcount() == std::streamsize(pixels->size());
}

std::vector<double> readTimes(const std::string& path) {
  std::ifstream in(path);
  std::vector<double> t;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    t.push_back(std::stod(line));
  }
  return t;
}

// Frames i = 1..n of the folder against the fake's pattern for sequences
// first_sequence[i-1]; returns the number of frames that are not exact.
int checkFrames(const std::string& dir, int n, const std::vector<std::uint32_t>& sequences) {
  int wrong = 0;
  for (int i = 1; i <= n; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%06d.pgm", i);
    int w = 0, h = 0;
    std::vector<unsigned char> px;
    if (!readPgm(dir + name, &w, &h, &px) || w != 320 || h != 240) {
      ++wrong;
      continue;
    }
    long bad = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (px[std::size_t(y) * std::size_t(w) + std::size_t(x)] != fakePixel(sequences[std::size_t(i - 1)], x, y))
          ++bad;
    if (bad != 0) ++wrong;
  }
  return wrong;
}

}  // namespace

TEST_CASE("record writes numbered PGM frames and times.txt, exact, in the plain layout") {
  FakeV4l2Device::reset(yuyvCamera());
  FakeV4l2Device::pushFrames(10);
  const std::string dir = freshDir("plain");
  std::string err;
  REQUIRE(record({"--camera", kFake, "--out", dir, "--frames", "10", "--width", "320", "--height", "240"}, &err) ==
          0);
  INFO(err);
  CHECK(contains(err, "/dev/didslam-fake-video0: 320 x 240 at 15 fps"));
  std::vector<std::uint32_t> seq;
  for (std::uint32_t i = 0; i < 10; ++i) seq.push_back(i);
  CHECK(checkFrames(dir, 10, seq) == 0);
  CHECK_FALSE(fs::exists(dir + "/frame_000011.pgm"));
  const std::vector<double> times = readTimes(dir + "/times.txt");
  REQUIRE(times.size() == 10);
  for (std::size_t i = 1; i < times.size(); ++i) CHECK(times[i] > times[i - 1]);
  CHECK_FALSE(FakeV4l2Device::stats().open);  // the camera was closed

#if DIDSLAM_TEST_HAS_FILE_PORT
  // The file port reads the folder as a plain sequence with these times.
  didslam::file::DatasetIndex index;
  std::string error;
  REQUIRE(didslam::file::openDataset(dir, 0.0, &index, &error) == didslam::Status::kOk);
  CHECK(index.layout == didslam::file::DatasetLayout::kPlain);
  REQUIRE(index.frame_paths.size() == 10);
  CHECK(index.frame_paths[0] == dir + "/frame_000001.pgm");
  CHECK(index.frame_paths[9] == dir + "/frame_000010.pgm");
  CHECK_FALSE(index.times_from_fps);
  CHECK(index.frame_times[3] == doctest::Approx(times[3]).epsilon(1e-12));
  CHECK(index.dropped_out_of_order == 0);
#else
  MESSAGE("this build has no file port: the folder was not read back through it");
#endif

  // A folder that already holds a recording is refused.
  FakeV4l2Device::pushFrames(1);
  CHECK(record({"--camera", kFake, "--out", dir, "--frames", "1"}, &err) == 2);
  CHECK(contains(err, "already holds a recording"));
  fs::remove_all(dir);
}

TEST_CASE("record rides out a camera unplugged and replugged mid-recording, and skips a short frame") {
  FakeV4l2Device::reset(yuyvCamera());
  FakeV4l2Device::pushFrames(3);
  const std::string dir = freshDir("replug");
  std::thread cable([] {
    // After the first three frames: unplug, wait, replug, give three more.
    for (int i = 0; i < 400 && FakeV4l2Device::stats().frames_produced < 3; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    FakeV4l2Device::unplug();
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    FakeV4l2Device::replug();
    FakeV4l2Device::shortNextFrame(100);
    FakeV4l2Device::pushFrames(4);
  });
  std::string err;
  const int status = record({"--camera", kFake, "--out", dir, "--frames", "6", "--reconnect-s", "5"}, &err);
  cable.join();
  INFO(err);
  CHECK(status == 0);
  CHECK(contains(err, "VIDIOC_DQBUF: No such device (ENODEV): the camera was unplugged; reopening"));
  CHECK(contains(err, "/dev/didslam-fake-video0 is back"));
  CHECK(contains(err, "short frame 0: bytesused 100 of"));
  // Frames 0-2 of the first stream, then frames 1-3 of the second (its frame 0 was short).
  CHECK(checkFrames(dir, 6, {0, 1, 2, 1, 2, 3}) == 0);
  const std::vector<double> times = readTimes(dir + "/times.txt");
  REQUIRE(times.size() == 6);
  for (std::size_t i = 1; i < times.size(); ++i) CHECK(times[i] > times[i - 1]);
  fs::remove_all(dir);
}

TEST_CASE("record: a camera that stays away, one that does not exist, one that is busy: exit 1 with the reason") {
  FakeV4l2Device::reset(yuyvCamera());
  std::string err;
  SUBCASE("lost for good: the frames so far stay a valid folder") {
    FakeV4l2Device::pushFrames(2);
    const std::string dir = freshDir("lost");
    std::thread cable([] {
      for (int i = 0; i < 400 && FakeV4l2Device::stats().frames_produced < 2; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      FakeV4l2Device::unplug();
    });
    CHECK(record({"--camera", kFake, "--out", dir, "--frames", "5", "--reconnect-s", "0.6"}, &err) == 1);
    cable.join();
    CHECK(contains(err, "the camera did not come back"));
    CHECK(checkFrames(dir, 2, {0, 1}) == 0);
    CHECK(readTimes(dir + "/times.txt").size() == 2);
    fs::remove_all(dir);
  }
  SUBCASE("no such device") {
    const std::string dir = freshDir("missing");
    CHECK(record({"--camera", "/dev/didslam-no-such-video9", "--out", dir}, &err) == 1);
    CHECK(err == "didslam record: /dev/didslam-no-such-video9: open: No such file or directory (ENOENT)\n");
    CHECK_FALSE(fs::exists(dir));  // nothing created for a camera that failed
  }
  SUBCASE("busy") {
    FakeV4l2Device::setBusyStreaming(true);
    const std::string dir = freshDir("busy");
    CHECK(record({"--camera", kFake, "--out", dir}, &err) == 1);
    CHECK(contains(err, "VIDIOC_S_FMT: Device or resource busy (EBUSY): another program is using the camera"));
    fs::remove_all(dir);
  }
  SUBCASE("no frames at all") {
    const std::string dir = freshDir("stall");
    CHECK(record({"--camera", kFake, "--out", dir, "--stall-s", "0.3"}, &err) == 1);
    CHECK(contains(err, "no frame for 0.3 s; giving up"));
    fs::remove_all(dir);
  }
}

TEST_CASE("record: bad usage is exit 2 with a one-line reason; --help is exit 0") {
  FakeV4l2Device::reset(yuyvCamera());
  std::string err;
  CHECK(record({"--help"}, &err) == 0);
  CHECK(record({"--out", "/tmp/x"}, &err) == 2);
  CHECK(err == "didslam record: missing --camera /dev/videoN (try 'didslam record --help')\n");
  CHECK(record({"--camera", kFake}, &err) == 2);
  CHECK(contains(err, "missing --out DIR"));
  CHECK(record({"--camera", kFake, "--out", "/tmp/x", "--frames", "-3"}, &err) == 2);
  CHECK(contains(err, "--frames needs a count >= 0, got '-3'"));
  CHECK(record({"--camera", kFake, "--out", "/tmp/x", "--frames", "ten"}, &err) == 2);
  CHECK(record({"--camera", kFake, "--out", "/tmp/x", "--width", "320"}, &err) == 2);
  CHECK(contains(err, "give both --width and --height"));
  CHECK(record({"--camera", kFake, "--out", "/tmp/x", "--fps", "nan"}, &err) == 2);
  CHECK(record({"--camera", kFake, "--out", "/tmp/x", "--buffers", "40"}, &err) == 2);
  CHECK(record({"--camera", kFake, "--out", "/tmp/x", "--bogus"}, &err) == 2);
  CHECK(err == "didslam record: unknown option '--bogus' (try 'didslam record --help')\n");
  CHECK(record({"--camera", kFake, "--out"}, &err) == 2);
  // Each message is one line.
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);
  CHECK_FALSE(fs::exists("/tmp/x"));  // nothing created on bad usage
}

TEST_CASE("record: Ctrl-C ends the recording cleanly, exit 0, the folder valid") {
  FakeV4l2Device::reset(yuyvCamera());
  FakeV4l2Device::pushFrames(3);
  const std::string dir = freshDir("interrupt");
  const pthread_t recorder = pthread_self();
  std::thread user([recorder] {
    // Three frames dequeued means the recording loop (and its handler) runs.
    for (int i = 0; i < 400 && FakeV4l2Device::stats().dqbuf_calls < 3; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    pthread_kill(recorder, SIGINT);
  });
  std::string err;
  const int status = record({"--camera", kFake, "--out", dir}, &err);  // no --frames: until Ctrl-C
  user.join();
  CHECK(status == 0);
  CHECK(checkFrames(dir, 3, {0, 1, 2}) == 0);
  CHECK(readTimes(dir + "/times.txt").size() == 3);
  CHECK_FALSE(fs::exists(dir + "/frame_000004.pgm"));
  fs::remove_all(dir);
}
