// Line and field scanning shared by the file port's text parsers (private).
//
// Every text format of the port is line based: '#' starts a comment that runs
// to the end of the line, fields are separated by blanks (and, for the EuRoC
// CSV files, commas), CR of CRLF files is ignored. Numbers are parsed with
// std::from_chars: locale-independent, correctly rounded, no allocation.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace didslam::file::detail {

/// The lines of a text, numbered from 1, each with its comment, its CR and its
/// surrounding blanks removed.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : text_(text) {}
  /// The next line (possibly empty); false at the end of the text.
  bool next(std::string_view* line, int* number);

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int number_ = 0;
};

/// Splits `line` at blanks (and at commas when `commas`), writing at most
/// `max` fields; returns how many fields the line has (which may exceed
/// `max`). With commas, empty fields between two commas count as fields.
int splitFields(std::string_view line, bool commas, std::string_view* fields, int max);

/// The whole of `s` as a double (a leading '+' allowed). Non-finite spellings
/// ("inf", "nan") parse; the caller decides whether to accept them.
bool parseDouble(std::string_view s, double* value);
/// The whole of `s` as a decimal integer (a leading '+' allowed).
bool parseInt64(std::string_view s, std::int64_t* value);
/// A time in seconds, also as exact nanoseconds: plain decimals ("12.5",
/// "1305031102.175304") are converted digit by digit, so the nanoseconds are
/// exact; other spellings ("1e3") go through double. False for text that is
/// not a number, non-finite values, or more than about 292 years.
bool parseSeconds(std::string_view s, double* seconds, std::int64_t* ns);

/// `token` for an error message: at most 32 characters, bytes outside
/// printable ASCII as '?', quoted.
std::string quoted(std::string_view token);
/// "name:line: reason" — the one-line error of a text file.
std::string lineError(const std::string& name, int line, const std::string& reason);
/// "name: reason" — the one-line error of a whole file.
std::string fileError(const std::string& name, const std::string& reason);

}  // namespace didslam::file::detail
