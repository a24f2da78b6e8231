// Line and field scanning for the file port's text parsers.
#include "text_fields.hpp"

#include <charconv>
#include <cmath>
#include <limits>

namespace didslam::file::detail {
namespace {

bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

std::string_view trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && isBlank(s[b])) ++b;
  while (e > b && isBlank(s[e - 1])) --e;
  return s.substr(b, e - b);
}

// from_chars accepts no leading '+'; writers that print one ("+1.5e-05")
// exist, so one is skipped when a digit or '.' follows.
std::string_view skipPlus(std::string_view s) {
  if (s.size() >= 2 && s[0] == '+' && (s[1] == '.' || (s[1] >= '0' && s[1] <= '9'))) s.remove_prefix(1);
  return s;
}

}  // namespace

bool LineReader::next(std::string_view* line, int* number) {
  if (pos_ >= text_.size()) return false;
  std::size_t end = text_.find('\n', pos_);
  if (end == std::string_view::npos) end = text_.size();
  std::string_view l = text_.substr(pos_, end - pos_);
  pos_ = end + 1;
  const std::size_t hash = l.find('#');
  if (hash != std::string_view::npos) l = l.substr(0, hash);
  *line = trim(l);
  *number = ++number_;
  return true;
}

int splitFields(std::string_view line, bool commas, std::string_view* fields, int max) {
  int count = 0;
  std::size_t i = 0;
  const std::size_t n = line.size();
  if (commas) {
    // Comma-separated, blanks around a field ignored; "a,,b" has an empty
    // middle field, and an empty line has none.
    if (trim(line).empty()) return 0;
    while (true) {
      std::size_t end = line.find(',', i);
      if (end == std::string_view::npos) end = n;
      if (count < max) fields[count] = trim(line.substr(i, end - i));
      ++count;
      if (end == n) break;
      i = end + 1;
    }
    return count;
  }
  while (i < n) {
    while (i < n && isBlank(line[i])) ++i;
    if (i >= n) break;
    std::size_t j = i;
    while (j < n && !isBlank(line[j])) ++j;
    if (count < max) fields[count] = line.substr(i, j - i);
    ++count;
    i = j;
  }
  return count;
}

bool parseDouble(std::string_view s, double* value) {
  s = skipPlus(s);
  if (s.empty()) return false;
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v, std::chars_format::general);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return false;
  *value = v;
  return true;
}

bool parseInt64(std::string_view s, std::int64_t* value) {
  s = skipPlus(s);
  if (s.empty()) return false;
  std::int64_t v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v, 10);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return false;
  *value = v;
  return true;
}

bool parseSeconds(std::string_view s, double* seconds, std::int64_t* ns) {
  double t = 0.0;
  if (!parseDouble(s, &t) || !std::isfinite(t)) return false;
  // About 292 years of nanoseconds fit an int64; keep a margin.
  constexpr double kMaxSeconds = 9.2e9;
  if (!(std::fabs(t) < kMaxSeconds)) return false;
  // Plain decimals digit by digit: a TUM time stamp of 1.3e9 s has more
  // significant digits than a double keeps at nanoseconds.
  std::string_view d = skipPlus(s);
  bool negative = false;
  if (!d.empty() && d[0] == '-') {
    negative = true;
    d.remove_prefix(1);
  }
  bool plain = !d.empty();
  int dots = 0;
  for (char c : d) {
    if (c == '.') ++dots;
    else if (c < '0' || c > '9') plain = false;
  }
  if (plain && dots <= 1 && d != ".") {
    std::int64_t whole = 0, frac = 0;
    std::size_t i = 0;
    for (; i < d.size() && d[i] != '.'; ++i) whole = whole * 10 + (d[i] - '0');  // < 9.2e9 checked above
    int digits = 0;
    bool round_up = false;
    if (i < d.size()) {
      for (++i; i < d.size(); ++i) {
        if (digits < 9) {
          frac = frac * 10 + (d[i] - '0');
          ++digits;
        } else if (digits == 9) {
          round_up = d[i] >= '5';  // half up on the first dropped digit
          ++digits;
        }
      }
    }
    for (; digits < 9; ++digits) frac *= 10;
    std::int64_t v = whole * 1000000000 + frac + (round_up ? 1 : 0);
    *ns = negative ? -v : v;
  } else {
    *ns = static_cast<std::int64_t>(std::llround(t * 1e9));
  }
  *seconds = t;
  return true;
}

std::string quoted(std::string_view token) {
  constexpr std::size_t kMax = 32;
  std::string out = "'";
  for (std::size_t i = 0; i < token.size() && i < kMax; ++i) {
    const unsigned char c = static_cast<unsigned char>(token[i]);
    out += (c >= 0x20 && c < 0x7f) ? char(c) : '?';
  }
  if (token.size() > kMax) out += "...";
  out += "'";
  return out;
}

std::string lineError(const std::string& name, int line, const std::string& reason) {
  return name + ":" + std::to_string(line) + ": " + reason;
}

std::string fileError(const std::string& name, const std::string& reason) { return name + ": " + reason; }

}  // namespace didslam::file::detail
