// Exact instruction counts of a code region from inside a benchmark run
// under callgrind: zero the counters, run, dump, and read the dump's
// "totals:" line back. The program is started as
//   valgrind --tool=callgrind --callgrind-out-file=FILE prog --callgrind FILE
// so that the n-th dump is FILE.n.
#pragma once

#include <valgrind/callgrind.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace didslam::bench {

class CallgrindCounter {
 public:
  /// out_file: the --callgrind-out-file valgrind was given (null: inactive).
  explicit CallgrindCounter(const char* out_file) : out_file_(out_file) {}

  /// True when a file was given and the program runs under valgrind.
  bool active() const { return out_file_ != nullptr && RUNNING_ON_VALGRIND; }

  /// Instructions of op(), or -1 when inactive or the dump is unreadable.
  /// With instrument = true, instrumentation is switched on only around op
  /// (for runs started with --instr-atstart=no).
  template <typename Op>
  long long count(Op&& op, bool instrument = false) {
    if (!active()) return -1;
    CALLGRIND_ZERO_STATS;
    if (instrument) CALLGRIND_START_INSTRUMENTATION;
    op();
    if (instrument) CALLGRIND_STOP_INSTRUMENTATION;
    CALLGRIND_DUMP_STATS_AT("measured");
    return readDumpTotal(++dumps_);
  }

 private:
  long long readDumpTotal(int n) const {
    const std::string name = std::string(out_file_) + "." + std::to_string(n);
    FILE* f = std::fopen(name.c_str(), "r");
    if (!f) return -1;
    char line[512];
    long long total = -1;
    while (std::fgets(line, sizeof line, f))
      if (std::strncmp(line, "totals:", 7) == 0) total = std::atoll(line + 7);
    std::fclose(f);
    std::remove(name.c_str());
    return total;
  }

  const char* out_file_;
  int dumps_ = 0;
};

}  // namespace didslam::bench
