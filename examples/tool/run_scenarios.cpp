// The scenario switches of `didslam run` (run_scenarios.hpp).
#include "run_scenarios.hpp"

#include "option_values.hpp"

namespace didslam::tool {

namespace {

constexpr long kMaxFrameIndex = 100000000L;

// "START:FRAMES" -> a range of `kind`; false on a bad value. An overlap is
// kept in s->error (reported after parsing, naming both ranges).
bool addRange(const char* name, Disturbance kind, const char* text, RunScenarios* s) {
  std::string f[2];
  long start = 0, frames = 0;
  if (splitFields(text, ':', f, 2) != 2 || !parseWholeNumber(f[0].c_str(), 1, kMaxFrameIndex, &start) ||
      !parseWholeNumber(f[1].c_str(), 1, kMaxFrameIndex, &frames))
    return false;
  const DisturbanceRange* other = s->frames.overlapping(start, frames);
  if (other != nullptr) {
    if (s->error.empty())
      s->error = std::string(name) + " " + text + " overlaps --" + toString(other->kind) + " " +
                 std::to_string(other->start) + ":" + std::to_string(other->frames) +
                 " (one disturbance a frame)";
    return true;
  }
  if (s->frames.add(kind, start, frames) == Status::kOk) return true;
  if (s->error.empty())
    s->error = "at most " + std::to_string(FrameDisturbance::kMaxRanges) + " --cover/--freeze/--blank ranges";
  return true;
}

// "FRAME:DEGREES[:FRAMES]".
bool parseShake(const char* text, sim::TrajectoryShake* shake) {
  std::string f[3];
  const int n = splitFields(text, ':', f, 3);
  long frame = 0, frames = 0;
  double degrees = 0;
  if (n < 2 || !parseWholeNumber(f[0].c_str(), 1, kMaxFrameIndex, &frame) ||
      !parseRealNumber(f[1].c_str(), -180.0, 180.0, &degrees) ||
      (n == 3 && !parseWholeNumber(f[2].c_str(), 1, kMaxFrameIndex, &frames)))
    return false;
  shake->frame = int(frame);
  shake->degrees = degrees;
  shake->frames = int(frames);
  return true;
}

}  // namespace

void addScenarioOptions(OptionParser& p, RunScenarios* s, bool* shake_given) {
  p.value("--cover", "--cover takes START:FRAMES, whole numbers from 1 (frame 0 is the metric start)",
          [s](const char* v) { return addRange("--cover", Disturbance::kCover, v, s); });
  p.value("--freeze", "--freeze takes START:FRAMES, whole numbers from 1 (frame 0 is the metric start)",
          [s](const char* v) { return addRange("--freeze", Disturbance::kFreeze, v, s); });
  p.value("--blank", "--blank takes START:FRAMES, whole numbers from 1 (frame 0 is the metric start)",
          [s](const char* v) { return addRange("--blank", Disturbance::kBlank, v, s); });
  p.value("--shake",
          "--shake takes FRAME:DEGREES[:FRAMES], FRAME and FRAMES from 1, DEGREES from -180 to 180",
          [s, shake_given](const char* v) { return *shake_given = parseShake(v, &s->shake); });
}

void shakeAsWarp(RunScenarios* s) {
  const sim::TrajectoryShake shake = s->shake;
  s->shake = sim::TrajectoryShake{};
  if (shake.frame < 0) return;
  const long frames = shake.frames > 0 ? shake.frames : kMaxFrameIndex;  // 0: to the end
  const DisturbanceRange* other = s->frames.overlapping(shake.frame, frames);
  if (other != nullptr && s->error.empty())
    s->error = "--shake at frame " + std::to_string(shake.frame) + " overlaps --" + toString(other->kind) +
               " " + std::to_string(other->start) + ":" + std::to_string(other->frames);
  else if (s->frames.add(Disturbance::kTurn, shake.frame, frames, shake.degrees) != Status::kOk && s->error.empty())
    s->error = "at most " + std::to_string(FrameDisturbance::kMaxRanges) + " scenario ranges";
}

void scenarioHelp(std::FILE* out) {
  std::fputs(
      "Scenarios that break tracking. Frames are numbered as frames.csv's 'frame' column\n"
      "(0 = the metric start, so START >= 1). --cover, --freeze and --blank may be\n"
      "repeated (the last --shake counts); their ranges (and a dataset's --shake) may\n"
      "touch, not overlap.\n"
      "Time stamps are unchanged; so is the ground truth, but for a synthetic --shake.\n"
      "  --cover START:FRAMES   the lens covered: FRAMES black frames (every pixel 0)\n"
      "  --freeze START:FRAMES  frozen: the last good image before START repeated FRAMES\n"
      "                  times, with the new frames' time stamps\n"
      "  --blank START:FRAMES   turned to a textureless wall: FRAMES uniform mid-grey\n"
      "                  (128) frames\n"
      "  --shake FRAME:DEGREES[:FRAMES]  the camera pans DEGREES (-180..180, positive to\n"
      "                  the right) about its own y axis between frames FRAME-1 and FRAME,\n"
      "                  and back after FRAMES frames (none: it stays turned). Synthetic\n"
      "                  sequence: the trajectory turns (the ground truth has the jump).\n"
      "                  Dataset or camera: the frames are warped as the turn would (the\n"
      "                  pinhole homography, lens distortion ignored, unseen parts black);\n"
      "                  their ground-truth positions stay right, the orientation does not.\n",
      out);
}

std::string scenarioSummary(const RunScenarios& s) {
  std::string text;
  char line[256];
  for (int i = 0; i < s.frames.rangeCount(); ++i) {
    const DisturbanceRange& r = s.frames.range(i);
    char what[96];
    std::snprintf(what, sizeof what, "%s",
                  r.kind == Disturbance::kCover   ? "black, every pixel 0"
                  : r.kind == Disturbance::kBlank ? "uniform grey 128"
                                                  : "the last good image repeated");
    if (r.kind == Disturbance::kTurn)
      std::snprintf(what, sizeof what, "warped as a pan of %+.1f deg, distortion ignored", r.degrees);
    if (r.frames >= kMaxFrameIndex)
      std::snprintf(line, sizeof line, "scenario    %s frames %ld-end (%s): %ld applied\n", toString(r.kind),
                    r.start, what, r.applied);
    else
      std::snprintf(line, sizeof line, "scenario    %s frames %ld-%ld (%s): %ld of %ld applied\n",
                    toString(r.kind), r.start, r.end() - 1, what, r.applied, r.frames);
    text += line;
  }
  if (s.frames.untouched() > 0) {
    std::snprintf(line, sizeof line, "scenario    %ld frames inside a range left untouched\n",
                  s.frames.untouched());
    text += line;
  }
  if (s.shake.frame >= 0) {
    char back[64] = "stays turned to the end";
    if (s.shake.frames > 0)
      std::snprintf(back, sizeof back, "turned back at frame %d", s.shake.frame + s.shake.frames);
    std::snprintf(line, sizeof line, "scenario    shake at frame %d: a pan of %+.1f deg about the camera's y axis, %s\n",
                  s.shake.frame, s.shake.degrees, back);
    text += line;
  }
  return text;
}

}  // namespace didslam::tool
