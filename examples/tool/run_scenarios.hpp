// The switches of `didslam run` for scenarios that break tracking: --cover,
// --freeze and --blank on any source (frame_disturbance.hpp) and --shake on
// the synthetic sequence (sim/trajectory.hpp), their help, and the lines the
// run's summary gives them.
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

/// --cover, --freeze, --blank (repeatable) and --shake. *synthetic_only is
/// set when --shake is given (it needs the synthetic sequence).
void addScenarioOptions(OptionParser& p, RunScenarios* s, bool* synthetic_only);

/// The help lines of the switches.
void scenarioHelp(std::FILE* out);

/// One summary line per range and one for the shake ("" when none).
std::string scenarioSummary(const RunScenarios& s);

}  // namespace didslam::tool
