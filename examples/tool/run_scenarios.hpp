// The switches of `didslam run` for scenarios that break tracking: --cover,
// --freeze and --blank on any source (frame_disturbance.hpp) and --shake (a
// turn of the synthetic trajectory, sim/trajectory.hpp, or a warp of a
// dataset's or camera's frames), their help, and the lines the run's summary
// gives them.
#pragma once

#include <cstdio>
#include <string>

#include <didslam/sim/trajectory.hpp>

#include "frame_disturbance.hpp"
#include "option_parser.hpp"

namespace didslam::tool {

struct RunScenarios {
  FrameDisturbance frames;
  sim::TrajectoryShake shake;  ///< copied into the synthetic camera's config
  std::string error;           ///< a range that overlaps another, found while parsing
};

/// --cover, --freeze, --blank (repeatable) and --shake. *shake_given is set
/// when --shake is given.
void addScenarioOptions(OptionParser& p, RunScenarios* s, bool* shake_given);

/// For a dataset or a camera: the shake becomes a range of turned frames
/// (FrameDisturbance kTurn: the image warped as the pan would, lens
/// distortion ignored); s->shake is cleared. An overlap goes to s->error.
void shakeAsWarp(RunScenarios* s);

/// The help lines of the switches.
void scenarioHelp(std::FILE* out);

/// One summary line per range and one for the shake ("" when none).
std::string scenarioSummary(const RunScenarios& s);

}  // namespace didslam::tool
