// The association-problem text format (issue 3): one validation problem per
// block, so anyone can replay a frame's decision.
//
//     # comments allowed anywhere (from '#' to the end of the line)
//     problem <m>
//     g <2m numbers: u1 v1 u2 v2 ...>
//     S <(2m)^2 numbers, row-major>
//     end
//
// Numbers may continue over several lines (S of m = 64 has 16384); a block
// ends at `end`. Problems are indexed from 0 in file order.
//
// The parser is tool-side, not core: it uses the standard library (strtod is
// correctly rounded, so a file written with %.17g replays bit-exactly, and
// newlib's strtod allocates, which the core may not). It works on an
// in-memory buffer.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace didslam::tool {

struct AssociationProblem {
  int index = 0;             ///< position in the file, from 0
  int line = 0;              ///< line of its `problem` keyword (from 1)
  int m = 0;
  std::vector<double> g;     ///< 2m
  std::vector<double> S;     ///< (2m)^2, column-major (S is symmetric)
  bool valid = false;        ///< false: `error` says why, at `error_line`
  int error_line = 0;
  std::string error;
};

/// Parse every block of `text`. A malformed block (wrong counts, non-numbers,
/// non-finite values, S not symmetric, m over `capacity`) is returned with
/// valid = false and a reason; parsing resumes at the next block. Text
/// outside blocks that is not a comment is reported as an invalid entry with
/// index -1. Symmetric positive definiteness is checked by the caller (the
/// validators report it).
std::vector<AssociationProblem> parseAssociationProblems(std::string_view text, int capacity);

/// One problem block, numbers printed with %.17g so parsing returns the same
/// doubles. g has 2m values, S is (2m)^2 column-major.
std::string formatAssociationProblem(int m, const double* g, const double* S);

}  // namespace didslam::tool
