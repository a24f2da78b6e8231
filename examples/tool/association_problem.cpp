// Parser and writer of the association-problem text format.
#include "association_problem.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace didslam::tool {
namespace {

struct Token {
  std::string_view text;
  int line;
};

std::vector<Token> tokenize(std::string_view text) {
  std::vector<Token> tokens;
  int line = 1;
  size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      ++i;
    } else if (c == '#') {
      while (i < text.size() && text[i] != '\n') ++i;
    } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++i;
    } else {
      const size_t start = i;
      while (i < text.size() && text[i] != '\n' && text[i] != '#' && text[i] != ' ' &&
             text[i] != '\t' && text[i] != '\r' && text[i] != '\f' && text[i] != '\v')
        ++i;
      tokens.push_back({text.substr(start, i - start), line});
    }
  }
  return tokens;
}

bool isKeyword(std::string_view t) {
  return t == "problem" || t == "g" || t == "S" || t == "end";
}

// strtod on a terminated copy; the whole token must be the number.
bool parseNumber(std::string_view t, double* out) {
  const std::string s(t);
  char* endp = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &endp);
  if (endp != s.c_str() + s.size() || s.empty()) return false;
  *out = v;  // ERANGE underflow to 0 or denormal is accepted; overflow is inf
  return true;
}

std::string quoted(std::string_view t) {
  std::string s = "'";
  s.append(t.substr(0, 40));
  if (t.size() > 40) s += "...";
  return s + "'";
}

class Parser {
 public:
  Parser(std::vector<Token> tokens, int capacity) : t_(std::move(tokens)), capacity_(capacity) {}

  std::vector<AssociationProblem> run() {
    std::vector<AssociationProblem> out;
    int index = 0;
    while (i_ < t_.size()) {
      if (t_[i_].text != "problem") {
        AssociationProblem stray;
        stray.index = -1;
        stray.line = stray.error_line = t_[i_].line;
        stray.error = "expected 'problem', got " + quoted(t_[i_].text) + " outside a problem block";
        out.push_back(std::move(stray));
        while (i_ < t_.size() && t_[i_].text != "problem") ++i_;
        continue;
      }
      AssociationProblem p;
      p.index = index++;
      p.line = t_[i_].line;
      ++i_;
      if (block(p)) {
        p.valid = true;
      } else {
        // Resume at the next block: after this block's `end`, or at the next
        // `problem` (a missing `end`).
        while (i_ < t_.size()) {
          if (t_[i_].text == "problem") break;
          if (t_[i_].text == "end") {
            ++i_;
            break;
          }
          ++i_;
        }
        p.g.clear();
        p.S.clear();
      }
      out.push_back(std::move(p));
    }
    return out;
  }

 private:
  int lastLine() const { return t_.empty() ? 1 : t_.back().line; }

  bool fail(AssociationProblem& p, int line, std::string message) {
    p.valid = false;
    p.error_line = line;
    p.error = std::move(message);
    return false;
  }

  bool expectKeyword(AssociationProblem& p, std::string_view keyword, const char* previous,
                     size_t previousCount) {
    if (i_ >= t_.size())
      return fail(p, lastLine(), "missing '" + std::string(keyword) + "' (end of file)");
    const Token& tok = t_[i_];
    if (tok.text != keyword) {
      if (tok.text == "problem")
        return fail(p, tok.line,
                    "missing '" + std::string(keyword) + "' before the next 'problem' (this line)");
      double v = 0.0;
      if (previous != nullptr && parseNumber(tok.text, &v))
        return fail(p, tok.line, std::string(previous) + " has more than " +
                                     std::to_string(previousCount) + " numbers");
      return fail(p, tok.line, "expected '" + std::string(keyword) + "', got " + quoted(tok.text));
    }
    ++i_;
    return true;
  }

  bool numbers(AssociationProblem& p, const char* what, size_t count, std::vector<double>* out) {
    out->clear();
    out->reserve(count);
    for (size_t k = 0; k < count; ++k) {
      if (i_ >= t_.size())
        return fail(p, lastLine(),
                    std::string(what) + " has " + std::to_string(k) + " of " +
                        std::to_string(count) + " numbers (end of file)");
      const Token& tok = t_[i_];
      if (isKeyword(tok.text))
        return fail(p, tok.line,
                    std::string(what) + " has " + std::to_string(k) + " of " +
                        std::to_string(count) + " numbers before " + quoted(tok.text));
      double v = 0.0;
      if (!parseNumber(tok.text, &v))
        return fail(p, tok.line, quoted(tok.text) + " in " + what + " is not a number");
      if (!std::isfinite(v))
        return fail(p, tok.line, "non-finite value " + quoted(tok.text) + " in " + what);
      out->push_back(v);
      ++i_;
    }
    return true;
  }

  bool block(AssociationProblem& p) {
    // problem <m>, m on the keyword's line.
    if (i_ >= t_.size() || t_[i_].line != p.line)
      return fail(p, p.line, "'problem' needs the pair count m on its line");
    const std::string_view mt = t_[i_].text;
    if (mt.empty() || mt.size() > 9 || mt.find_first_not_of("0123456789") != std::string_view::npos)
      return fail(p, p.line, "pair count " + quoted(mt) + " is not a non-negative integer");
    p.m = std::atoi(std::string(mt).c_str());
    if (p.m > capacity_)
      return fail(p, p.line, "m = " + std::to_string(p.m) + " exceeds the capacity M_max = " +
                                 std::to_string(capacity_));
    ++i_;
    const size_t n = 2 * size_t(p.m);
    if (!expectKeyword(p, "g", nullptr, 0)) return false;
    if (!numbers(p, "g", n, &p.g)) return false;
    if (!expectKeyword(p, "S", "g", n)) return false;
    const int sLine = t_[i_ - 1].line;
    std::vector<double> rowMajor;
    if (!numbers(p, "S", n * n, &rowMajor)) return false;
    if (!expectKeyword(p, "end", "S", n * n)) return false;
    p.S.assign(n * n, 0.0);
    for (size_t r = 0; r < n; ++r)
      for (size_t c = 0; c < n; ++c) p.S[c * n + r] = rowMajor[r * n + c];
    // Symmetric to rounding: |S_rc - S_cr| <= 1e-9 sqrt(S_rr S_cc).
    for (size_t c = 0; c < n; ++c)
      for (size_t r = c + 1; r < n; ++r) {
        const double a = p.S[c * n + r], b = p.S[r * n + c];
        const double scale = std::sqrt(std::fabs(p.S[r * n + r] * p.S[c * n + c]));
        if (std::fabs(a - b) > 1e-9 * scale) {
          char buf[160];
          std::snprintf(buf, sizeof buf, "S is not symmetric: S(%zu,%zu) = %.9g but S(%zu,%zu) = %.9g",
                        r, c, a, c, r, b);
          return fail(p, sLine, buf);
        }
      }
    return true;
  }

  std::vector<Token> t_;
  int capacity_;
  size_t i_ = 0;
};

}  // namespace

std::vector<AssociationProblem> parseAssociationProblems(std::string_view text, int capacity) {
  return Parser(tokenize(text), capacity).run();
}

std::string formatAssociationProblem(int m, const double* g, const double* S) {
  const int n = 2 * m;
  std::string out = "problem " + std::to_string(m) + "\ng";
  char buf[40];
  for (int i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf, " %.17g", g[i]);
    out += buf;
  }
  out += "\nS\n";
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      std::snprintf(buf, sizeof buf, c == 0 ? "%.17g" : " %.17g", S[size_t(c) * n + r]);
      out += buf;
    }
    out += "\n";
  }
  out += "end\n";
  return out;
}

}  // namespace didslam::tool
