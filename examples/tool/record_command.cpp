// didslam record --camera /dev/videoN --out DIR [--frames N] [...]: saves a
// live camera's grey frames and their time stamps as a plain folder that the
// file port reads back (port/file: didslam/file/dataset.hpp, "Plain"), so a
// live session can be replayed exactly with `didslam run --dataset DIR`.
//
// Layout: DIR/frame_000001.pgm, frame_000002.pgm, … (8-bit binary PGM, in
// natural order) and DIR/times.txt with one time in seconds a line, the i-th
// for the i-th frame ('#' lines are comments) — the camera's monotonic time
// stamp. Each frame is written as it arrives (to a .part file, renamed when
// complete, then its time appended and flushed), so an interrupted recording
// leaves a folder the file port reads.
//
// Policy on a lost camera (the port is mechanism only, STYLE 3): close and
// reopen it every half second until --reconnect-s has passed, then give up.
// A corrupt frame is skipped and counted; no frame for --stall-s is a failure.
#include <didslam/v4l2/v4l2_camera.hpp>

#include <signal.h>
#include <time.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <filesystem>
#include <functional>
#include <string>
#include <system_error>

#include "commands.hpp"
#include "option_parser.hpp"
#include "option_values.hpp"

namespace {

using didslam::CameraFormat;
using didslam::CameraRequest;
using didslam::Frame;
using didslam::Status;
using didslam::v4l2::V4l2Camera;
using didslam::tool::OptionParser;

void printUsage(std::FILE* out) {
  std::fprintf(out,
               "usage: didslam record --camera /dev/videoN --out DIR [--frames N] [--width W --height H]\n"
               "                      [--fps F] [--buffers B] [--reconnect-s S] [--stall-s S]\n"
               "\n"
               "Saves the camera's frames, as grey, into DIR (created if needed; it must not\n"
               "already hold a recording) as frame_000001.pgm, frame_000002.pgm, ... and\n"
               "times.txt (one time in seconds a line, the camera's monotonic clock): the plain\n"
               "folder layout `didslam run --dataset DIR` replays.\n"
               "\n"
               "  --camera DEV      the V4L2 capture node (required)\n"
               "  --out DIR         where to write (required)\n"
               "  --frames N        stop after N frames (default 0: until Ctrl-C)\n"
               "  --width/--height  requested size (default: the camera's current one);\n"
               "                    the camera's nearest size is used and reported\n"
               "  --fps F           requested frame rate (default: the camera's current one)\n"
               "  --buffers B       mmap buffers, 2..16 (default 4)\n"
               "  --reconnect-s S   how long to keep reopening a lost camera (default 5)\n"
               "  --stall-s S       fail when no frame arrives for S seconds (default 5)\n"
               "\n"
               "Exit status: 0 recorded, 2 bad usage, 1 the camera failed (frames written so\n"
               "far stay a valid folder).\n");
}

const char* const kCommand = "didslam record";
const char* const kHint = "try 'didslam record --help'";

double monotonicSeconds() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

volatile sig_atomic_t g_interrupted = 0;
void onInterrupt(int) { g_interrupted = 1; }

// Ctrl-C ends the recording cleanly; the previous handler comes back after.
struct InterruptGuard {
  struct sigaction old_int{};
  struct sigaction old_term{};
  InterruptGuard() {
    g_interrupted = 0;
    struct sigaction sa{};
    sa.sa_handler = onInterrupt;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
  }
  ~InterruptGuard() {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
  }
};

bool writePgm(const std::string& path, const Frame& f) {
  std::FILE* out = std::fopen(path.c_str(), "wb");
  if (out == nullptr) return false;
  bool ok = std::fprintf(out, "P5\n%d %d\n255\n", f.image.width, f.image.height) > 0;
  for (int y = 0; ok && y < f.image.height; ++y)
    ok = std::fwrite(f.image.row(y), 1, std::size_t(f.image.width), out) == std::size_t(f.image.width);
  ok = std::fclose(out) == 0 && ok;
  return ok;
}

Status openCamera(V4l2Camera& camera, const CameraRequest& request, CameraFormat* granted) {
  Status s = camera.open();
  if (s == Status::kOk) s = camera.configure(request, granted);
  if (s == Status::kOk) s = camera.start();
  if (s != Status::kOk) camera.close();
  return s;
}

struct RecordOptions {
  const char* device = nullptr;
  const char* out_dir = nullptr;
  long frames = 0;
  long width = 0;
  long height = 0;
  long buffers = 4;
  double fps = 0.0;
  double reconnect_s = 5.0;
  double stall_s = 5.0;
};

// Option values: a whole number in [lo, hi]; seconds (or a rate) > 0, or >= 0.
std::function<bool(const char*)> whole(long lo, long hi, long* dst) {
  return [=](const char* v) { return didslam::tool::parseWholeNumber(v, lo, hi, dst); };
}
std::function<bool(const char*)> seconds(bool zero_ok, double* dst) {
  return [=](const char* v) {
    return didslam::tool::parseRealNumber(v, 0.0, std::numeric_limits<double>::max(), dst) &&
           (zero_ok || *dst > 0.0);
  };
}

OptionParser::Parsed parseRecordOptions(int argc, char** argv, RecordOptions* o) {
  OptionParser p(kCommand, kHint, printUsage);
  const auto path = [](const char** dst) {
    return [dst](const char* v) {
      *dst = v;
      return *v != '\0';
    };
  };
  p.value("--camera", "--camera needs a device path", path(&o->device));
  p.value("--out", "--out needs a folder", path(&o->out_dir));
  p.quotedValue("--frames", "--frames needs a count >= 0, got", whole(0, 100000000, &o->frames));
  p.quotedValue("--width", "--width needs a positive number, got", whole(1, 100000, &o->width));
  p.quotedValue("--height", "--height needs a positive number, got", whole(1, 100000, &o->height));
  p.quotedValue("--buffers", "--buffers needs a count in 2..16, got",
                whole(2, didslam::v4l2::kMaxBuffers, &o->buffers));
  p.quotedValue("--fps", "--fps needs a rate > 0, got", seconds(false, &o->fps));
  p.quotedValue("--reconnect-s", "--reconnect-s needs seconds >= 0, got", seconds(true, &o->reconnect_s));
  p.quotedValue("--stall-s", "--stall-s needs seconds > 0, got", seconds(false, &o->stall_s));
  OptionParser::Parsed parsed = p.parse(argc, argv);
  if (parsed != OptionParser::Parsed::kOk) return parsed;
  const char* missing = nullptr;
  if (o->device == nullptr) missing = "missing --camera /dev/videoN";
  else if (o->out_dir == nullptr) missing = "missing --out DIR";
  else if ((o->width == 0) != (o->height == 0)) missing = "give both --width and --height, or neither";
  if (missing == nullptr) return parsed;
  p.usageError(missing);
  return OptionParser::Parsed::kBad;
}

// One recording: the camera, the folder and what has been written.
class Recording {
 public:
  explicit Recording(const RecordOptions& o) : o_(o), dir_(o.out_dir), camera_(v4l2Options(o)) {
    request_ = CameraRequest{int(o.width), int(o.height), o.fps};
  }
  ~Recording() {
    if (times_ != nullptr) std::fclose(times_);
  }

  // The folder is fresh, the camera started, the folder and times.txt
  // created: 0, else the exit status (reason printed).
  int start() {
    const std::string times_path = dir_ + "/times.txt";
    std::error_code ec;
    // A folder that holds a recording is not mixed into.
    if (std::filesystem::exists(times_path, ec) || std::filesystem::exists(dir_ + "/frame_000001.pgm", ec)) {
      std::fprintf(stderr, "didslam record: %s: already holds a recording (times.txt or frame_000001.pgm); "
                   "choose an empty folder\n", o_.out_dir);
      return 2;
    }
    if (openCamera(camera_, request_, &granted_) != Status::kOk) {
      std::fprintf(stderr, "didslam record: %s\n", camera_.lastError().c_str());
      return 1;
    }
    // Created only once the camera works, so a failed start leaves nothing behind.
    std::filesystem::create_directories(dir_, ec);
    if (ec || !std::filesystem::is_directory(dir_, ec)) {
      std::fprintf(stderr, "didslam record: %s: cannot create the folder: %s\n", o_.out_dir,
                   ec ? ec.message().c_str() : "not a folder");
      return 1;
    }
    printFormat();
    times_ = std::fopen(times_path.c_str(), "w");
    if (times_ == nullptr) {
      std::fprintf(stderr, "didslam record: %s: cannot write: %s\n", times_path.c_str(), std::strerror(errno));
      return 1;
    }
    std::fprintf(times_, "# didslam record %s, %d x %d: time of each frame in seconds (camera monotonic clock)\n",
                 o_.device, granted_.width, granted_.height);
    std::fflush(times_);
    first_width_ = granted_.width;
    first_height_ = granted_.height;
    return 0;
  }

  // Frames until --frames, Ctrl-C or a failure; the exit status.
  int run() {
    last_frame_s_ = monotonicSeconds();
    while ((o_.frames == 0 || written_ < o_.frames) && g_interrupted == 0) {
      Frame f;
      // A short wait keeps Ctrl-C responsive; stalls are judged over many.
      const Status s = camera_.acquire(200, &f);
      const Next next = s == Status::kTimeout      ? onTimeout()
                        : s == Status::kBadData    ? onBadFrame()
                        : s == Status::kDeviceLost ? reconnect()
                        : s != Status::kOk         ? onFailure()
                                                   : save(f);
      if (next == Next::kStop) break;
    }
    return status_;
  }

  void finish() {
    std::fclose(times_);
    times_ = nullptr;
    camera_.close();
    std::printf("recorded %ld frames into %s (%d x %d; %ld bad frames skipped, %d reconnects%s)\n", written_,
                o_.out_dir, first_width_, first_height_, bad_, reconnects_,
                g_interrupted != 0 ? "; interrupted" : "");
  }

 private:
  enum class Next { kGoOn, kStop };

  static didslam::v4l2::V4l2Options v4l2Options(const RecordOptions& o) {
    didslam::v4l2::V4l2Options options;
    options.device = o.device;
    options.buffer_count = int(o.buffers);
    return options;
  }

  void printFormat() const {
    std::fprintf(stderr, "didslam record: %s: %d x %d", o_.device, granted_.width, granted_.height);
    if (granted_.fps > 0.0) std::fprintf(stderr, " at %.3g fps", granted_.fps);
    if (o_.width != 0 && (granted_.width != o_.width || granted_.height != o_.height))
      std::fprintf(stderr, " (asked for %ld x %ld: the camera's nearest size)", o_.width, o_.height);
    std::fprintf(stderr, "\n");
  }

  Next stop(int status) {
    status_ = status;
    return Next::kStop;
  }

  Next onTimeout() {
    if (monotonicSeconds() - last_frame_s_ <= o_.stall_s) return Next::kGoOn;
    std::fprintf(stderr, "didslam record: %s: no frame for %.3g s; giving up\n", o_.device, o_.stall_s);
    return stop(1);
  }

  Next onBadFrame() {
    ++bad_;
    std::fprintf(stderr, "didslam record: %s (skipped)\n", camera_.lastError().c_str());
    return Next::kGoOn;
  }

  Next onFailure() {
    std::fprintf(stderr, "didslam record: %s\n", camera_.lastError().c_str());
    return stop(1);
  }

  // Policy on a lost camera: reopen it every half second until
  // --reconnect-s has passed; it must come back at the same size.
  Next reconnect() {
    std::fprintf(stderr, "didslam record: %s; reopening for up to %.3g s\n", camera_.lastError().c_str(),
                 o_.reconnect_s);
    camera_.close();
    const double give_up = monotonicSeconds() + o_.reconnect_s;
    Status r = Status::kDeviceLost;
    while (g_interrupted == 0) {
      r = openCamera(camera_, request_, &granted_);
      if (r == Status::kOk || monotonicSeconds() >= give_up) break;
      timespec half{0, 500000000};
      nanosleep(&half, nullptr);
    }
    if (r != Status::kOk) {
      if (g_interrupted != 0) return Next::kStop;
      std::fprintf(stderr, "didslam record: %s: the camera did not come back (%s)\n", o_.device,
                   camera_.lastError().c_str());
      return stop(1);
    }
    if (granted_.width != first_width_ || granted_.height != first_height_) {
      std::fprintf(stderr, "didslam record: %s came back at %d x %d, not %d x %d; stopping\n", o_.device,
                   granted_.width, granted_.height, first_width_, first_height_);
      return stop(1);
    }
    ++reconnects_;
    std::fprintf(stderr, "didslam record: %s is back\n", o_.device);
    last_frame_s_ = monotonicSeconds();
    return Next::kGoOn;
  }

  // The frame to its .pgm (through a .part file), then its time.
  Next save(const Frame& f) {
    last_frame_s_ = monotonicSeconds();
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06ld.pgm", written_ + 1);
    const std::string path = dir_ + "/" + name;
    const std::string part = path + ".part";
    const bool saved = writePgm(part, f);
    const double t_s = double(f.timestamp_ns) * 1e-9;
    // kDeviceLost from release: the next acquire says so and reopens.
    static_cast<void>(camera_.release());
    if (!saved || std::rename(part.c_str(), path.c_str()) != 0) {
      std::fprintf(stderr, "didslam record: %s: cannot write: %s\n", path.c_str(), std::strerror(errno));
      std::remove(part.c_str());
      return stop(1);
    }
    std::fprintf(times_, "%.9f\n", t_s);
    std::fflush(times_);
    ++written_;
    return Next::kGoOn;
  }

  const RecordOptions& o_;
  const std::string dir_;
  V4l2Camera camera_;
  CameraRequest request_;
  CameraFormat granted_;
  std::FILE* times_ = nullptr;
  long written_ = 0;
  long bad_ = 0;
  int reconnects_ = 0;
  int status_ = 0;
  int first_width_ = 0;
  int first_height_ = 0;
  double last_frame_s_ = 0;
};

}  // namespace

int recordCommand(int argc, char** argv) {
  RecordOptions o;
  if (const auto parsed = parseRecordOptions(argc, argv, &o); parsed != OptionParser::Parsed::kOk)
    return didslam::tool::exitStatusOf(parsed);
  Recording recording(o);
  if (const int st = recording.start(); st != 0) return st;
  InterruptGuard interrupt_guard;
  const int status = recording.run();
  recording.finish();
  return status;
}
