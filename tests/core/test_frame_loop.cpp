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
  int budget = 1000;
  std::uint32_t init_sequence = 0;
  int skipped = 0, seen = 0;
  Status init(const Frame& f) {
    init_sequence = f.sequence;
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
