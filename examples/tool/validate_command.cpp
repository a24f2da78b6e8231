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
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "association_problem.hpp"
#include "commands.hpp"
#include "option_parser.hpp"

namespace {

using didslam::BatchValidator;
using didslam::ConfigD;
using didslam::ValidationMethod;
using didslam::tool::OptionParser;

void usage(std::FILE* out) {
  std::fprintf(out,
               "usage: didslam validate [--method hohct|jcbb|onepoint|ic|none|all]\n"
               "                        [--confidence 0.95] [--r-max 3] [--hypothesis-budget N]\n"
               "                        [--node-budget N] FILE\n"
               "Replays each association problem of FILE ('-' for stdin) through the chosen\n"
               "validator(s) (default hohct) and prints one line per problem and method.\n");
}

const char* const kCommand = "didslam validate";
const char* const kHint = "try 'didslam validate --help'";

// "didslam validate: <reason> (try ...)"; 2, the exit status of bad input.
int usageError(const std::string& reason) { return didslam::tool::usageError(kCommand, kHint, reason); }

struct ValidateOptions {
  std::vector<ValidationMethod> methods{ValidationMethod::kHohct};
  didslam::ValidationOptions validation;
  const char* path = nullptr;
};

bool parseLong(const char* s, long long* out) {
  char* end = nullptr;
  const long long v = std::strtoll(s, &end, 10);
  if (end == s || *end != '\0') return false;
  *out = v;
  return true;
}

bool parseMethods(const char* v, std::vector<ValidationMethod>* methods) {
  if (std::strcmp(v, "hohct") == 0) *methods = {ValidationMethod::kHohct};
  else if (std::strcmp(v, "jcbb") == 0) *methods = {ValidationMethod::kJcbb};
  else if (std::strcmp(v, "onepoint") == 0) *methods = {ValidationMethod::kOnePointRansac};
  else if (std::strcmp(v, "ic") == 0) *methods = {ValidationMethod::kIndividual};
  else if (std::strcmp(v, "none") == 0) *methods = {ValidationMethod::kNone};
  else if (std::strcmp(v, "all") == 0)
    *methods = {ValidationMethod::kHohct, ValidationMethod::kJcbb, ValidationMethod::kIndividual,
                ValidationMethod::kNone, ValidationMethod::kOnePointRansac};
  else return false;
  return true;
}

// A budget (--hypothesis-budget, --node-budget): an integer >= 1.
std::function<bool(const char*)> budget(std::int64_t* dst) {
  return [dst](const char* v) {
    long long b = 0;
    if (!parseLong(v, &b) || b < 1) return false;
    *dst = b;
    return true;
  };
}

OptionParser::Parsed parseValidateOptions(int argc, char** argv, ValidateOptions* o) {
  OptionParser p(kCommand, kHint, usage);
  p.value("--method", "--method is one of hohct, jcbb, onepoint, ic, none, all",
          [o](const char* v) { return parseMethods(v, &o->methods); });
  p.value("--confidence", "--confidence needs a number in (0, 1)", [o](const char* v) {
    char* end = nullptr;
    const double c = std::strtod(v, &end);
    if (*end != '\0' || !(c > 0.0 && c < 1.0)) return false;
    o->validation.confidence = c;
    return true;
  });
  p.value("--r-max", "--r-max needs an integer in 0..16", [o](const char* v) {
    long long r = 0;
    if (!parseLong(v, &r) || r < 0 || r > didslam::kMaxRejectDepth) return false;
    o->validation.max_rejected = int(r);
    return true;
  });
  p.value("--hypothesis-budget", "a budget needs an integer >= 1", budget(&o->validation.hypothesis_budget));
  p.value("--node-budget", "a budget needs an integer >= 1", budget(&o->validation.node_budget));
  p.positional("exactly one FILE", [o](const char* v) {
    if (o->path != nullptr) return false;
    o->path = v;
    return true;
  });
  const OptionParser::Parsed parsed = p.parse(argc, argv);
  if (parsed == OptionParser::Parsed::kOk && o->path == nullptr) {
    p.usageError("missing FILE");
    return OptionParser::Parsed::kBad;
  }
  return parsed;
}

// The whole of FILE, or of stdin for '-'.
bool readInput(const char* path, std::string* text) {
  if (std::strcmp(path, "-") == 0) {
    text->assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
    return true;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  *text = ss.str();
  return true;
}

// A problem the parser accepted may still have an S that is not symmetric
// positive definite (the parser checked symmetry).
bool positiveDefinite(const didslam::tool::AssociationProblem& p) {
  const int n = 2 * p.m;
  if (n == 0) return true;
  const Eigen::Map<const Eigen::MatrixXd> S(p.S.data(), n, n);
  return Eigen::LLT<Eigen::MatrixXd>(S).info() == Eigen::Success;
}

// One method's line for one problem; false (reason printed) when the
// validator failed.
bool validateLine(BatchValidator<ConfigD>& validator, ValidationMethod method, const char* path,
                  const didslam::tool::AssociationProblem& p, std::string* lines) {
  const int n = 2 * p.m;
  std::uint8_t accepted[ConfigD::kMaxPairs];
  didslam::ValidationResult<double> res;
  const didslam::ConstMatrixView<double> view(p.S.data(), n, n, n > 0 ? n : 1);
  const auto t0 = std::chrono::steady_clock::now();
  const didslam::Status s = validator.validate(method, view, p.g.data(), accepted, &res);
  const auto t1 = std::chrono::steady_clock::now();
  if (!didslam::ok(s)) {
    std::fprintf(stderr, "%s:%d: problem %d: %s: %s\n", path, p.line, p.index,
                 didslam::toString(method), didslam::toString(s));
    return false;
  }
  std::string flags(size_t(p.m), '0');
  for (int j = 0; j < p.m; ++j) flags[j] = accepted[j] ? '1' : '0';
  char buf[256];
  std::snprintf(buf, sizeof buf,
                " r=%d d2=%.9g threshold=%.9g evaluated=%lld budget_hit=%d time_us=%.2f\n",
                res.r, res.d2, res.threshold, static_cast<long long>(res.evaluated),
                res.budget_hit ? 1 : 0, std::chrono::duration<double, std::micro>(t1 - t0).count());
  *lines += std::to_string(p.index) + " " + didslam::toString(method) + " accepted=" + flags + buf;
  return true;
}

// One problem through every method, printed only when every one succeeded;
// false (reason printed) when the problem is malformed or a method failed.
bool validateProblem(BatchValidator<ConfigD>& validator, const ValidateOptions& o,
                     const didslam::tool::AssociationProblem& p) {
  if (!p.valid) {
    if (p.index < 0)
      std::fprintf(stderr, "%s:%d: %s\n", o.path, p.error_line, p.error.c_str());
    else
      std::fprintf(stderr, "%s:%d: problem %d: %s\n", o.path, p.error_line, p.index, p.error.c_str());
    return false;
  }
  if (!positiveDefinite(p)) {
    std::fprintf(stderr, "%s:%d: problem %d: S is not positive definite\n", o.path, p.line, p.index);
    return false;
  }
  std::string lines;
  for (ValidationMethod method : o.methods)
    if (!validateLine(validator, method, o.path, p, &lines)) return false;
  std::fputs(lines.c_str(), stdout);
  return true;
}

}  // namespace

int validateCommand(int argc, char** argv) {
  ValidateOptions o;
  if (const auto parsed = parseValidateOptions(argc, argv, &o); parsed != OptionParser::Parsed::kOk)
    return didslam::tool::exitStatusOf(parsed);
  std::string text;
  if (!readInput(o.path, &text)) return usageError(std::string("cannot read ") + o.path);
  auto validator = std::make_unique<BatchValidator<ConfigD>>();  // large: not on the stack
  if (!didslam::ok(validator->configure(o.validation))) return usageError("invalid validator options");
  int status = 0;
  for (const auto& p : didslam::tool::parseAssociationProblems(text, ConfigD::kMaxPairs))
    if (!validateProblem(*validator, o, p)) status = 2;  // the other problems still run
  return status;
}
