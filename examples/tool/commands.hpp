// The subcommands of the `didslam` tool. Each lives in <name>_command.cpp and
// takes (argc, argv) with argv[0] = the subcommand's name; it returns the
// process exit status: 0 success, 2 bad usage or malformed input (after a
// one-line reason on stderr), 1 anything else that failed.
//
// To add one: declare it here and add a row to kCommands in main.cpp. A
// subcommand that needs a port exists only where the port was built
// (DIDSLAM_TOOL_HAS_FILE, DIDSLAM_TOOL_HAS_V4L2: examples/tool/CMakeLists.txt).
#pragma once

int validateCommand(int argc, char** argv);
int demoCommand(int argc, char** argv);
int runCommand(int argc, char** argv);
int plotCommand(int argc, char** argv);
#if DIDSLAM_TOOL_HAS_FILE
int evalCommand(int argc, char** argv);    // reads TUM files through port_file
#endif
#if DIDSLAM_TOOL_HAS_V4L2
int recordCommand(int argc, char** argv);  // a live camera through port_v4l2
#endif
