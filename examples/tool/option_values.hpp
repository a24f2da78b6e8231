// Numbers given on the command line of the `didslam` subcommands: the whole
// argument must be the number (no trailing text), in range, finite.
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

namespace didslam::tool {

/// A whole number in [lo, hi]; false for null, empty, trailing text or out of range.
inline bool parseWholeNumber(const char* text, long lo, long hi, long* out) {
  if (text == nullptr || *text == '\0') return false;
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (errno != 0 || *end != '\0' || v < lo || v > hi) return false;
  *out = v;
  return true;
}

/// A finite real number in [lo, hi]; false for null, empty, trailing text,
/// NaN/Inf or out of range.
inline bool parseRealNumber(const char* text, double lo, double hi, double* out) {
  if (text == nullptr || *text == '\0') return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (errno != 0 || *end != '\0' || !std::isfinite(v) || v < lo || v > hi) return false;
  *out = v;
  return true;
}

/// Splits "a:b:c" at each `sep` into at most `max` parts; the count, or -1
/// for null text or more than `max` parts. Parts may be empty (the number
/// parsers above then refuse them).
inline int splitFields(const char* text, char sep, std::string* parts, int max) {
  if (text == nullptr) return -1;
  int n = 0;
  const char* begin = text;
  for (const char* c = text;; ++c) {
    if (*c != sep && *c != '\0') continue;
    if (n == max) return -1;
    parts[n++].assign(begin, c);
    if (*c == '\0') return n;
    begin = c + 1;
  }
}

}  // namespace didslam::tool
