// didslam — command-line tool over the library: `didslam <subcommand> ...`.
// The tool is not the core: it may use the standard library freely.
#include <cstdio>
#include <cstring>

#include <didslam/build_config.hpp>

#include "commands.hpp"

namespace {

struct Command {
  const char* name;
  int (*run)(int argc, char** argv);
  const char* summary;
};

// The dispatch table: one row per subcommand (declared in commands.hpp).
const Command kCommands[] = {
    {"run", runCommand,
     "the SLAM engine on the synthetic sequence, a dataset or a camera"},
    {"plot", plotCommand, "run.png of a run's output folder: trajectory, error, matches"},
#if DIDSLAM_TOOL_HAS_FILE
    {"eval", evalCommand, "ATE (SE(3), Sim(3)) and RPE of a trajectory against ground truth"},
#endif
#if DIDSLAM_TOOL_HAS_V4L2
    {"record", recordCommand, "save a live camera's frames and time stamps for replay"},
#endif
    {"demo", demoCommand,
     "the EKF on the built-in measurement-level simulation, with its error"},
    {"validate", validateCommand,
     "replay association problems through HOHCT, JCBB, IC or none (SPEC §5)"},
};

void printHelp(std::FILE* out) {
  std::fprintf(out, "usage: didslam <subcommand> [options] [arguments]\n\nsubcommands:\n");
  for (const Command& c : kCommands) std::fprintf(out, "  %-10s %s\n", c.name, c.summary);
  std::fprintf(out,
               "\n`didslam <subcommand> --help` describes one subcommand.\n"
               "Exit status: 0 success, 2 bad usage or malformed input, 1 other failure.\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "didslam: missing subcommand (try 'didslam --help')\n");
    return 2;
  }
  const char* name = argv[1];
  if (std::strcmp(name, "--help") == 0 || std::strcmp(name, "-h") == 0 ||
      std::strcmp(name, "help") == 0) {
    printHelp(stdout);
    return 0;
  }
  if (std::strcmp(name, "--version") == 0) {
    std::printf("didslam %s\n", DIDSLAM_VERSION_STRING);
    return 0;
  }
  for (const Command& c : kCommands)
    if (std::strcmp(name, c.name) == 0) return c.run(argc - 1, argv + 1);
  std::fprintf(stderr, "didslam: unknown subcommand '%s' (try 'didslam --help')\n", name);
  return 2;
}
