// `didslam validate`: replay association problems (association_problem.hpp)
// through the batch validators, one line per problem and method:
//   <index> <method> accepted=<m 0/1 flags> r=<r> d2=<D²> threshold=<chi2>
//       evaluated=<n> budget_hit=<0|1> time_us=<t>
// Everything but time_us is deterministic. A malformed problem gets one
// message on stderr naming its index and line, nothing on stdout, and makes
// the exit status 2; the other problems still run. The validators run in
// double (BatchValidator<ConfigD>), capacity M_max.
#include <didslam/validation.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "association_problem.hpp"
#include "commands.hpp"

namespace {

using didslam::BatchValidator;
using didslam::ConfigD;
using didslam::ValidationMethod;

void usage(std::FILE* out) {
  std::fprintf(out,
               "usage: didslam validate [--method hohct|jcbb|onepoint|ic|none|all]\n"
               "                        [--confidence 0.95] [--r-max 3] [--hypothesis-budget N]\n"
               "                        [--node-budget N] FILE\n"
               "Replays each association problem of FILE ('-' for stdin) through the chosen\n"
               "validator(s) (default hohct) and prints one line per problem and method.\n");
}

int bad(const char* reason) {
  std::fprintf(stderr, "didslam validate: %s (try 'didslam validate --help')\n", reason);
  return 2;
}

bool parseLong(const char* s, long long* out) {
  char* end = nullptr;
  const long long v = std::strtoll(s, &end, 10);
  if (end == s || *end != '\0') return false;
  *out = v;
  return true;
}

}  // namespace

int validateCommand(int argc, char** argv) {
  std::vector<ValidationMethod> methods{ValidationMethod::kHohct};
  didslam::ValidationOptions options;
  const char* path = nullptr;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0) {
      usage(stdout);
      return 0;
    } else if (std::strcmp(a, "--method") == 0) {
      const char* v = value();
      if (v == nullptr) return bad("--method needs a value");
      if (std::strcmp(v, "hohct") == 0) methods = {ValidationMethod::kHohct};
      else if (std::strcmp(v, "jcbb") == 0) methods = {ValidationMethod::kJcbb};
      else if (std::strcmp(v, "onepoint") == 0) methods = {ValidationMethod::kOnePointRansac};
      else if (std::strcmp(v, "ic") == 0) methods = {ValidationMethod::kIndividual};
      else if (std::strcmp(v, "none") == 0) methods = {ValidationMethod::kNone};
      else if (std::strcmp(v, "all") == 0)
        methods = {ValidationMethod::kHohct, ValidationMethod::kJcbb,
                   ValidationMethod::kIndividual, ValidationMethod::kNone,
                   ValidationMethod::kOnePointRansac};
      else return bad("--method is one of hohct, jcbb, onepoint, ic, none, all");
    } else if (std::strcmp(a, "--confidence") == 0) {
      const char* v = value();
      char* end = nullptr;
      const double c = v ? std::strtod(v, &end) : 0.0;
      if (v == nullptr || *end != '\0' || !(c > 0.0 && c < 1.0))
        return bad("--confidence needs a number in (0, 1)");
      options.confidence = c;
    } else if (std::strcmp(a, "--r-max") == 0) {
      const char* v = value();
      long long r = 0;
      if (v == nullptr || !parseLong(v, &r) || r < 0 || r > didslam::kMaxRejectDepth)
        return bad("--r-max needs an integer in 0..16");
      options.maxRejected = int(r);
    } else if (std::strcmp(a, "--hypothesis-budget") == 0 || std::strcmp(a, "--node-budget") == 0) {
      const char* v = value();
      long long b = 0;
      if (v == nullptr || !parseLong(v, &b) || b < 1) return bad("a budget needs an integer >= 1");
      (a[2] == 'h' ? options.hypothesisBudget : options.nodeBudget) = b;
    } else if (a[0] == '-' && a[1] != '\0') {
      return bad((std::string("unknown option ") + a).c_str());
    } else if (path != nullptr) {
      return bad("exactly one FILE");
    } else {
      path = a;
    }
  }
  if (path == nullptr) return bad("missing FILE");

  std::string text;
  if (std::strcmp(path, "-") == 0) {
    text.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  } else {
    std::ifstream in(path, std::ios::binary);
    if (!in) return bad((std::string("cannot read ") + path).c_str());
    std::ostringstream ss;
    ss << in.rdbuf();
    text = ss.str();
  }

  auto validator = std::make_unique<BatchValidator<ConfigD>>();  // large: not on the stack
  if (!didslam::ok(validator->configure(options))) return bad("invalid validator options");

  const std::vector<didslam::tool::AssociationProblem> problems =
      didslam::tool::parseAssociationProblems(text, ConfigD::kMaxPairs);
  int status = 0;
  for (const auto& p : problems) {
    if (!p.valid) {
      if (p.index < 0)
        std::fprintf(stderr, "%s:%d: %s\n", path, p.errorLine, p.error.c_str());
      else
        std::fprintf(stderr, "%s:%d: problem %d: %s\n", path, p.errorLine, p.index,
                     p.error.c_str());
      status = 2;
      continue;
    }
    const int n = 2 * p.m;
    // S must be symmetric positive definite (the parser checked symmetry).
    if (n > 0) {
      const Eigen::Map<const Eigen::MatrixXd> S(p.S.data(), n, n);
      if (Eigen::LLT<Eigen::MatrixXd>(S).info() != Eigen::Success) {
        std::fprintf(stderr, "%s:%d: problem %d: S is not positive definite\n", path, p.line,
                     p.index);
        status = 2;
        continue;
      }
    }
    // All methods first, printing only when every one succeeded.
    std::string lines;
    bool failed = false;
    for (ValidationMethod method : methods) {
      std::uint8_t accepted[ConfigD::kMaxPairs];
      didslam::ValidationResult<double> res;
      const didslam::ConstMatrixView<double> view(p.S.data(), n, n, n > 0 ? n : 1);
      const auto t0 = std::chrono::steady_clock::now();
      const didslam::Status s =
          validator->validate(method, view, p.g.data(), accepted, &res);
      const auto t1 = std::chrono::steady_clock::now();
      if (!didslam::ok(s)) {
        std::fprintf(stderr, "%s:%d: problem %d: %s: %s\n", path, p.line, p.index,
                     didslam::toString(method), didslam::toString(s));
        failed = true;
        break;
      }
      std::string flags(size_t(p.m), '0');
      for (int j = 0; j < p.m; ++j) flags[j] = accepted[j] ? '1' : '0';
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    " r=%d d2=%.9g threshold=%.9g evaluated=%lld budget_hit=%d time_us=%.2f\n",
                    res.r, res.d2, res.threshold, static_cast<long long>(res.evaluated),
                    res.budgetHit ? 1 : 0,
                    std::chrono::duration<double, std::micro>(t1 - t0).count());
      lines += std::to_string(p.index) + " " + didslam::toString(method) + " accepted=" + flags +
               buf;
    }
    if (failed) {
      status = 2;
      continue;
    }
    std::fputs(lines.c_str(), stdout);
  }
  return status;
}
