// runFrameLoop: the application's frame loop — acquire, the metric start on
// the first good frame, process, release — written once for the tool, the
// benchmarks, the firmware and the engine tests.
//
// It is application code kept beside the core, not part of it: the core
// never calls it (STYLE 1, the core is pushed into). It lives in the public
// headers because all four callers already include them and one of them is
// bare-metal firmware: a header-only template over the caller's types, with
// no heap, no exceptions and no I/O of its own.
#pragma once

#include <didslam/image.hpp>
#include <didslam/status.hpp>

namespace didslam {

/// Why runFrameLoop returned.
enum class FrameLoopEnd {
  kEndOfStream,  ///< the source said kEndOfStream after the metric start
  kStopped,      ///< the sink's wantFrame() said no more
  kNoFirstFrame, ///< the source failed (or ended) before a good first frame
  kInitFailed,   ///< the sink's init() failed on a good frame (or said kNotFound until the source ended)
  kSourceFailed, ///< an acquire failed after the metric start and the sink stopped
};

struct FrameLoopOutcome {
  FrameLoopEnd end = FrameLoopEnd::kEndOfStream;
  Status status = Status::kOk;  ///< the status that ended it (kOk when stopped)
};

/// Runs `engine` over the frames of `source` until the source ends, the sink
/// stops it, or something fails.
///
/// Source: CameraPort's acquire(int timeout_ms, Frame*) and release() (a
///   CameraPort, already started, or any object with that contract: a port
///   wrapped in the application's recovery policy, a replay of frames in
///   memory). The loop holds at most one frame and releases every frame it
///   acquired with kOk.
/// EngineT: processFrame(const Frame&) returning a result passed to the sink
///   (Engine, or a wrapper: several engines side by side, an instrumented one).
/// Sink, the caller's policy and outputs:
///   Status init(const Frame&)  the metric start (Engine::init with the
///       caller's calibration and points) on the first frame acquired kOk;
///       the frame is released after it, whatever it returns. kNotFound
///       means "not on this frame" (a start waiting for its marker to be
///       seen): the loop asks wantFrame() and tries init() on the next
///       frame; the source ending first ends the loop with kInitFailed and
///       kNotFound.
///   bool acquireFailed(Status) an acquire returned neither kOk nor
///       kEndOfStream, before or after the metric start: true skips the
///       frame and acquires again (kBadData: the port's contract says the
///       next acquire continues), false stops the loop.
///   bool wantFrame()           asked before each acquire after the metric
///       start, and after each frame init() said kNotFound (frame budgets,
///       an interrupt).
///   void processed(const Frame&, const Result&)  each processed frame, after
///       release: the frame's pixels may be gone, its fields are valid.
template <typename Source, typename EngineT, typename Sink>
FrameLoopOutcome runFrameLoop(Source& source, EngineT& engine, Sink& sink, int timeout_ms) {
  Frame frame;
  Status st = Status::kOk;
  bool acquired_one = false;  // a frame came kOk (and init() said "not on this one")
  for (;;) {
    st = source.acquire(timeout_ms, &frame);
    if (st == Status::kOk) {
      st = sink.init(frame);
      static_cast<void>(source.release());
      if (st == Status::kOk) break;
      if (st != Status::kNotFound) return FrameLoopOutcome{FrameLoopEnd::kInitFailed, st};
      acquired_one = true;
      if (!sink.wantFrame()) return FrameLoopOutcome{FrameLoopEnd::kStopped, Status::kOk};
      continue;
    }
    if (st == Status::kEndOfStream && acquired_one)
      return FrameLoopOutcome{FrameLoopEnd::kInitFailed, Status::kNotFound};
    if (st == Status::kEndOfStream || !sink.acquireFailed(st))
      return FrameLoopOutcome{FrameLoopEnd::kNoFirstFrame, st};
  }

  while (sink.wantFrame()) {
    st = source.acquire(timeout_ms, &frame);
    if (st == Status::kEndOfStream) return FrameLoopOutcome{FrameLoopEnd::kEndOfStream, st};
    if (st != Status::kOk) {
      if (sink.acquireFailed(st)) continue;
      return FrameLoopOutcome{FrameLoopEnd::kSourceFailed, st};
    }
    const auto result = engine.processFrame(frame);
    static_cast<void>(source.release());
    sink.processed(frame, result);
  }
  return FrameLoopOutcome{FrameLoopEnd::kStopped, Status::kOk};
}

}  // namespace didslam
