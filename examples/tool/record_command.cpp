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
#include <string>
#include <system_error>

#include "commands.hpp"
#include "option_values.hpp"

namespace {

using didslam::CameraFormat;
using didslam::CameraRequest;
using didslam::Frame;
using didslam::Status;
using didslam::v4l2::V4l2Camera;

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

int usageError(const char* reason, const char* arg = nullptr) {
  if (arg != nullptr)
    std::fprintf(stderr, "didslam record: %s '%s' (try 'didslam record --help')\n", reason, arg);
  else
    std::fprintf(stderr, "didslam record: %s (try 'didslam record --help')\n", reason);
  return 2;
}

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

}  // namespace

int recordCommand(int argc, char** argv) {
  const char* device = nullptr;
  const char* out_dir = nullptr;
  long frames = 0;
  long width = 0;
  long height = 0;
  long buffers = 4;
  double fps = 0.0;
  double reconnect_s = 5.0;
  double stall_s = 5.0;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0) {
      printUsage(stdout);
      return 0;
    }
    const bool has_value = i + 1 < argc;
    const char* v = has_value ? argv[i + 1] : nullptr;
    if (std::strcmp(a, "--camera") == 0) {
      if (!has_value || *v == '\0') return usageError("--camera needs a device path");
      device = v;
    } else if (std::strcmp(a, "--out") == 0) {
      if (!has_value || *v == '\0') return usageError("--out needs a folder");
      out_dir = v;
    } else if (std::strcmp(a, "--frames") == 0) {
      if (!didslam::tool::parseWholeNumber(v, 0, 100000000, &frames)) return usageError("--frames needs a count >= 0, got", v ? v : "");
    } else if (std::strcmp(a, "--width") == 0) {
      if (!didslam::tool::parseWholeNumber(v, 1, 100000, &width)) return usageError("--width needs a positive number, got", v ? v : "");
    } else if (std::strcmp(a, "--height") == 0) {
      if (!didslam::tool::parseWholeNumber(v, 1, 100000, &height)) return usageError("--height needs a positive number, got", v ? v : "");
    } else if (std::strcmp(a, "--buffers") == 0) {
      if (!didslam::tool::parseWholeNumber(v, 2, didslam::v4l2::kMaxBuffers, &buffers))
        return usageError("--buffers needs a count in 2..16, got", v ? v : "");
    } else if (std::strcmp(a, "--fps") == 0) {
      if (!didslam::tool::parseRealNumber(v, 0.0, std::numeric_limits<double>::max(), &fps) || !(fps > 0.0)) return usageError("--fps needs a rate > 0, got", v ? v : "");
    } else if (std::strcmp(a, "--reconnect-s") == 0) {
      if (!didslam::tool::parseRealNumber(v, 0.0, std::numeric_limits<double>::max(), &reconnect_s)) return usageError("--reconnect-s needs seconds >= 0, got", v ? v : "");
    } else if (std::strcmp(a, "--stall-s") == 0) {
      if (!didslam::tool::parseRealNumber(v, 0.0, std::numeric_limits<double>::max(), &stall_s) || !(stall_s > 0.0))
        return usageError("--stall-s needs seconds > 0, got", v ? v : "");
    } else {
      return usageError("unknown option", a);
    }
    ++i;  // every option takes one value
  }
  if (device == nullptr) return usageError("missing --camera /dev/videoN");
  if (out_dir == nullptr) return usageError("missing --out DIR");
  if ((width == 0) != (height == 0)) return usageError("give both --width and --height, or neither");

  // A folder that holds a recording is not mixed into.
  const std::string dir = out_dir;
  const std::string times_path = dir + "/times.txt";
  std::error_code ec;
  if (std::filesystem::exists(times_path, ec) || std::filesystem::exists(dir + "/frame_000001.pgm", ec)) {
    std::fprintf(stderr, "didslam record: %s: already holds a recording (times.txt or frame_000001.pgm); "
                 "choose an empty folder\n", out_dir);
    return 2;
  }

  didslam::v4l2::V4l2Options options;
  options.device = device;
  options.buffer_count = int(buffers);
  V4l2Camera camera(options);
  const CameraRequest request{int(width), int(height), fps};
  CameraFormat granted;
  Status s = openCamera(camera, request, &granted);
  if (s != Status::kOk) {
    std::fprintf(stderr, "didslam record: %s\n", camera.lastError().c_str());
    return 1;
  }
  // Created only once the camera works, so a failed start leaves nothing behind.
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir, ec)) {
    std::fprintf(stderr, "didslam record: %s: cannot create the folder: %s\n", out_dir,
                 ec ? ec.message().c_str() : "not a folder");
    return 1;
  }
  std::fprintf(stderr, "didslam record: %s: %d x %d", device, granted.width, granted.height);
  if (granted.fps > 0.0) std::fprintf(stderr, " at %.3g fps", granted.fps);
  if (width != 0 && (granted.width != width || granted.height != height))
    std::fprintf(stderr, " (asked for %ld x %ld: the camera's nearest size)", width, height);
  std::fprintf(stderr, "\n");

  std::FILE* times = std::fopen(times_path.c_str(), "w");
  if (times == nullptr) {
    std::fprintf(stderr, "didslam record: %s: cannot write: %s\n", times_path.c_str(), std::strerror(errno));
    return 1;
  }
  std::fprintf(times, "# didslam record %s, %d x %d: time of each frame in seconds (camera monotonic clock)\n",
               device, granted.width, granted.height);
  std::fflush(times);

  InterruptGuard interrupt_guard;
  long written = 0;
  long bad = 0;
  int reconnects = 0;
  int status = 0;
  int first_width = granted.width;
  int first_height = granted.height;
  double last_frame_s = monotonicSeconds();
  while ((frames == 0 || written < frames) && g_interrupted == 0) {
    Frame f;
    // A short wait keeps Ctrl-C responsive; stalls are judged over many.
    s = camera.acquire(200, &f);
    if (s == Status::kTimeout) {
      if (monotonicSeconds() - last_frame_s > stall_s) {
        std::fprintf(stderr, "didslam record: %s: no frame for %.3g s; giving up\n", device, stall_s);
        status = 1;
        break;
      }
      continue;
    }
    if (s == Status::kBadData) {
      ++bad;
      std::fprintf(stderr, "didslam record: %s (skipped)\n", camera.lastError().c_str());
      continue;
    }
    if (s == Status::kDeviceLost) {
      std::fprintf(stderr, "didslam record: %s; reopening for up to %.3g s\n", camera.lastError().c_str(),
                   reconnect_s);
      camera.close();
      const double give_up = monotonicSeconds() + reconnect_s;
      Status r = Status::kDeviceLost;
      while (g_interrupted == 0) {
        r = openCamera(camera, request, &granted);
        if (r == Status::kOk || monotonicSeconds() >= give_up) break;
        timespec half{0, 500000000};
        nanosleep(&half, nullptr);
      }
      if (r != Status::kOk) {
        if (g_interrupted != 0) break;
        std::fprintf(stderr, "didslam record: %s: the camera did not come back (%s)\n", device,
                     camera.lastError().c_str());
        status = 1;
        break;
      }
      if (granted.width != first_width || granted.height != first_height) {
        std::fprintf(stderr, "didslam record: %s came back at %d x %d, not %d x %d; stopping\n", device,
                     granted.width, granted.height, first_width, first_height);
        status = 1;
        break;
      }
      ++reconnects;
      std::fprintf(stderr, "didslam record: %s is back\n", device);
      last_frame_s = monotonicSeconds();
      continue;
    }
    if (s != Status::kOk) {
      std::fprintf(stderr, "didslam record: %s\n", camera.lastError().c_str());
      status = 1;
      break;
    }
    last_frame_s = monotonicSeconds();
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06ld.pgm", written + 1);
    const std::string path = dir + "/" + name;
    const std::string part = path + ".part";
    const bool saved = writePgm(part, f);
    const double t_s = double(f.timestamp_ns) * 1e-9;
    const Status released = camera.release();
    if (!saved || std::rename(part.c_str(), path.c_str()) != 0) {
      std::fprintf(stderr, "didslam record: %s: cannot write: %s\n", path.c_str(), std::strerror(errno));
      std::remove(part.c_str());
      status = 1;
      break;
    }
    std::fprintf(times, "%.9f\n", t_s);
    std::fflush(times);
    ++written;
    if (released != Status::kOk) continue;  // kDeviceLost: the next acquire says so and reopens
  }
  std::fclose(times);
  camera.close();
  std::printf("recorded %ld frames into %s (%d x %d; %ld bad frames skipped, %d reconnects%s)\n", written, out_dir,
              first_width, first_height, bad, reconnects, g_interrupted != 0 ? "; interrupted" : "");
  return status;
}
