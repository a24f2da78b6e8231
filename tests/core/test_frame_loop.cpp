// runFrameLoop (include/didslam/frame_loop.hpp): which status ends the loop,
// which frames are skipped, and that every frame acquired is released once —
// over a scripted source and a stand-in engine, so each case is exact.
#include <doctest/doctest.h>

#include <didslam/frame_loop.hpp>

using namespace didslam;

namespace {

// Acquire answers the scripted statuses in turn, then kEndOfStream.
struct ScriptedSource {
  const Status* script;
  int length;
  int next = 0;
  int held = 0;       ///< frames acquired and not yet released
  int released = 0;
  Status acquire(int, Frame* frame) {
    REQUIRE(held == 0);  // one frame at a time, as the port contract says
    if (next >= length) return Status::kEndOfStream;
    const Status st = script[next];
    frame->sequence = std::uint32_t(next++);
    if (st == Status::kOk) ++held;
    return st;
  }
  Status release() {
    REQUIRE(held == 1);
    --held;
    ++released;
    return Status::kOk;
  }
};

struct CountingEngine {
  int processed = 0;
  Status processFrame(const Frame&) {
    ++processed;
    return Status::kOk;
  }
};

// Skips bad data, stops on anything else; a budget of frames after init.
struct Sink {
  Status init_status = Status::kOk;
  int wait_frames = 0;  ///< init() says kNotFound this many times first
  int init_calls = 0;
  int budget = 1000;
  std::uint32_t init_sequence = 0;
  int skipped = 0, seen = 0;
  Status init(const Frame& f) {
    init_sequence = f.sequence;
    if (init_calls++ < wait_frames) return Status::kNotFound;
    return init_status;
  }
  bool acquireFailed(Status st) {
    if (st != Status::kBadData) return false;
    ++skipped;
    return true;
  }
  bool wantFrame() const { return seen < budget; }
  void processed(const Frame&, Status) { ++seen; }
};

constexpr Status kOk = Status::kOk;
constexpr Status kBad = Status::kBadData;

}  // namespace

TEST_CASE("frame loop: the metric start on the first good frame, then every frame to the end") {
  const Status script[] = {kBad, kBad, kOk, kOk, kBad, kOk};
  ScriptedSource src{script, 6};
  CountingEngine engine;
  Sink sink;
  const FrameLoopOutcome end = runFrameLoop(src, engine, sink, 0);
  CHECK(end.end == FrameLoopEnd::kEndOfStream);
  CHECK(sink.init_sequence == 2);
  CHECK(sink.skipped == 3);
  CHECK(engine.processed == 2);
  CHECK(sink.seen == 2);
  CHECK(src.released == 3);  // the init frame too
  CHECK(src.held == 0);
}

TEST_CASE("frame loop: the failures, each with its status") {
  CountingEngine engine;
  SUBCASE("the stream ends before a good frame") {
    const Status script[] = {kBad};
    ScriptedSource src{script, 1};
    Sink sink;
    const FrameLoopOutcome end = runFrameLoop(src, engine, sink, 0);
    CHECK(end.end == FrameLoopEnd::kNoFirstFrame);
    CHECK(end.status == Status::kEndOfStream);
  }
  SUBCASE("the source fails before a good frame") {
    const Status script[] = {Status::kDeviceLost, kOk};
    ScriptedSource src{script, 2};
    Sink sink;
    const FrameLoopOutcome end = runFrameLoop(src, engine, sink, 0);
    CHECK(end.end == FrameLoopEnd::kNoFirstFrame);
    CHECK(end.status == Status::kDeviceLost);
  }
  SUBCASE("the metric start fails: its frame is released, nothing processed") {
    const Status script[] = {kOk, kOk};
    ScriptedSource src{script, 2};
    Sink sink;
    sink.init_status = Status::kDegenerate;
    const FrameLoopOutcome end = runFrameLoop(src, engine, sink, 0);
    CHECK(end.end == FrameLoopEnd::kInitFailed);
    CHECK(end.status == Status::kDegenerate);
    CHECK(src.released == 1);
    CHECK(engine.processed == 0);
  }
  SUBCASE("the source fails after the start") {
    const Status script[] = {kOk, kOk, Status::kTimeout, kOk};
    ScriptedSource src{script, 4};
    Sink sink;
    const FrameLoopOutcome end = runFrameLoop(src, engine, sink, 0);
    CHECK(end.end == FrameLoopEnd::kSourceFailed);
    CHECK(end.status == Status::kTimeout);
    CHECK(engine.processed == 1);
  }
  SUBCASE("the sink's budget stops it") {
    const Status script[] = {kOk, kOk, kOk, kOk};
    ScriptedSource src{script, 4};
    Sink sink;
    sink.budget = 2;
    const FrameLoopOutcome end = runFrameLoop(src, engine, sink, 0);
    CHECK(end.end == FrameLoopEnd::kStopped);
    CHECK(engine.processed == 2);
    CHECK(src.next == 3);  // no acquire beyond the budget
  }
}

// The script of the waiting cases, and one run of it.
struct WaitingRun {
  ScriptedSource src;
  CountingEngine engine;
  Sink sink;
  FrameLoopOutcome end;
  WaitingRun(int wait_frames, Status init_status, int budget) : src{kWaitScript, 6} {
    sink.wait_frames = wait_frames;
    sink.init_status = init_status;
    sink.budget = budget;
    end = runFrameLoop(src, engine, sink, 0);
  }
  static constexpr Status kWaitScript[] = {kOk, kBad, kOk, kOk, kOk, kOk};
};

TEST_CASE("frame loop: a start that waits (kNotFound) is tried on each good frame until it succeeds") {
  SUBCASE("it starts on the third good frame and processes the rest") {
    const WaitingRun run(2, kOk, 1000);
    CHECK(run.end.end == FrameLoopEnd::kEndOfStream);
    CHECK(run.sink.init_calls == 3);
    CHECK(run.sink.init_sequence == 3);
    CHECK(run.sink.skipped == 1);
    CHECK(run.engine.processed == 2);
    CHECK(run.src.released == 5);
    CHECK(run.src.held == 0);
  }
  SUBCASE("the source ends first: kInitFailed with kNotFound, every frame released") {
    const WaitingRun run(100, kOk, 1000);
    CHECK(run.end.end == FrameLoopEnd::kInitFailed);
    CHECK(run.end.status == Status::kNotFound);
    CHECK(run.sink.init_calls == 5);
    CHECK(run.engine.processed == 0);
    CHECK(run.src.released == 5);
  }
  SUBCASE("the sink stops it while waiting") {
    const WaitingRun run(100, kOk, 0);
    CHECK(run.end.end == FrameLoopEnd::kStopped);
    CHECK(run.sink.init_calls == 1);
    CHECK(run.src.released == 1);
    CHECK(run.src.held == 0);
  }
  SUBCASE("a failure after waiting ends it with that failure") {
    const WaitingRun run(1, Status::kDegenerate, 1000);
    CHECK(run.end.end == FrameLoopEnd::kInitFailed);
    CHECK(run.end.status == Status::kDegenerate);
    CHECK(run.sink.init_calls == 2);
  }
}
