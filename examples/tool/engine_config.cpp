// `key = value` parsing of the engine's runtime parameters (engine_config.hpp).
// One table maps each key to its field, its kind and its range, so parsing,
// listing and range checks cannot drift apart.
#include "engine_config.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace didslam::tool {

namespace {

using P = EngineParams<float>;

enum class Kind { kReal, kInt, kInt64, kMethod };

struct Key {
  const char* name;
  Kind kind;
  double lo, hi;           // inclusive range of the value
  bool lo_open;            // lo itself excluded (sigmas > 0, probabilities in (0, 1))
  float P::*real;          // the field, by kind (nullptr where not that kind)
  int P::*integer;
  // Nested fields are reached through accessors: member pointers cannot
  // name a member of a member.
  float* (*nested_real)(P&);
  int* (*nested_int)(P&);
  double* (*nested_double)(P&);
  std::int64_t* (*nested_int64)(P&);
};

constexpr double kInf = 1e300;
constexpr int kMaxKeys = 64;

Key real(const char* n, float P::*f, double lo, double hi, bool open) {
  return Key{n, Kind::kReal, lo, hi, open, f, nullptr, nullptr, nullptr, nullptr, nullptr};
}
Key integer(const char* n, int P::*f, double lo, double hi) {
  return Key{n, Kind::kInt, lo, hi, false, nullptr, f, nullptr, nullptr, nullptr, nullptr};
}

const Key* keys(int* count) {
  static const Key table[] = {
      real("sigma_a", &P::sigma_a, 0, kInf, true),
      real("sigma_alpha", &P::sigma_alpha, 0, kInf, true),
      real("sigma_px", &P::sigma_px, 0, kInf, true),
      real("sigma_r0", &P::sigma_r0, 0, kInf, true),
      real("sigma_q0", &P::sigma_q0, 0, kInf, true),
      real("sigma_v0", &P::sigma_v0, 0, kInf, true),
      real("sigma_w0", &P::sigma_w0, 0, kInf, true),
      real("sigma_reference_m", &P::sigma_reference_m, 0, kInf, true),
      real("chi2_search", &P::chi2_search, 0, kInf, true),
      real("n_sigma", &P::n_sigma, 0, kInf, true),
      real("max_search_area_px", &P::max_search_area_px, 0, kInf, true),
      Key{"search_budget_windows", Kind::kInt64, 1, 1e15, false, nullptr, nullptr, nullptr,
          nullptr, nullptr, [](P& p) { return &p.search_budget_windows; }},
      real("tau_ncc", &P::tau_ncc, -1, 1, false),
      Key{"validator", Kind::kMethod, 0, 0, false, nullptr, nullptr, nullptr, nullptr, nullptr,
          nullptr},
      Key{"validation.confidence", Kind::kReal, 0, 1, true, nullptr, nullptr, nullptr, nullptr,
          [](P& p) { return &p.validation.confidence; }, nullptr},
      Key{"validation.max_rejected", Kind::kInt, 0, kMaxRejectDepth, false, nullptr, nullptr,
          nullptr, [](P& p) { return &p.validation.max_rejected; }, nullptr, nullptr},
      Key{"validation.hypothesis_budget", Kind::kInt64, 1, 1e15, false, nullptr, nullptr,
          nullptr, nullptr, nullptr, [](P& p) { return &p.validation.hypothesis_budget; }},
      Key{"validation.node_budget", Kind::kInt64, 1, 1e15, false, nullptr, nullptr, nullptr,
          nullptr, nullptr, [](P& p) { return &p.validation.node_budget; }},
      real("alpha_min", &P::alpha_min, 0, 3.14159265358979, true),
      real("b_min", &P::b_min, 0, kInf, false),
      real("candidate_wait_s", &P::candidate_wait_s, 0, kInf, true),
      real("depth_prior_m", &P::depth_prior_m, 0, kInf, true),
      real("rho_prior_ratio", &P::rho_prior_ratio, 0, kInf, true),
      integer("track_half_window_px", &P::track_half_window_px, 1, 1000),
      real("candidate_min_depth_m", &P::candidate_min_depth_m, 0, kInf, true),
      real("tau_track", &P::tau_track, -1, 1, false),
      integer("candidate_max_age", &P::candidate_max_age, 1, 1000000),
      integer("max_promotions_per_frame", &P::max_promotions_per_frame, 0, 1000000),
      integer("min_features_on_screen", &P::min_features_on_screen, 0, 1000000),
      Key{"detector.cell_size_px", Kind::kInt, 1, 100000, false, nullptr, nullptr, nullptr,
          [](P& p) { return &p.detector.cell_size_px; }, nullptr, nullptr},
      Key{"detector.min_score", Kind::kReal, 0, kInf, false, nullptr, nullptr,
          [](P& p) { return &p.detector.min_score; }, nullptr, nullptr, nullptr},
      Key{"detector.max_cells_per_call", Kind::kInt, 1, 1000000, false, nullptr, nullptr,
          nullptr, [](P& p) { return &p.detector.max_cells_per_call; }, nullptr, nullptr},
      integer("age_max", &P::age_max, 1, 1000000),
      integer("reject_max", &P::reject_max, 1, 1000000),
      real("max_gap_s", &P::max_gap_s, 0, kInf, true),
      integer("lost_frames", &P::lost_frames, 1, 1000000),
  };
  static_assert(sizeof table / sizeof table[0] <= kMaxKeys, "seen[] holds every key");
  *count = int(sizeof table / sizeof table[0]);
  return table;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// A whole-string number; strtod on a NUL-terminated copy.
bool parseNumber(std::string_view v, double* out) {
  const std::string s(v);
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double d = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE) return false;
  *out = d;
  return true;
}

// Applies one value to `p`; on failure *why says what was wrong.
bool apply(const Key& k, std::string_view value, P& p, std::string* why) {
  if (k.kind == Kind::kMethod) {
    if (value == "hohct") p.validator = ValidationMethod::kHohct;
    else if (value == "jcbb") p.validator = ValidationMethod::kJcbb;
    else if (value == "onepoint") p.validator = ValidationMethod::kOnePointRansac;
    else if (value == "ic") p.validator = ValidationMethod::kIndividual;
    else if (value == "none") p.validator = ValidationMethod::kNone;
    else {
      *why = "validator takes hohct, jcbb, onepoint, ic or none";
      return false;
    }
    return true;
  }
  double d = 0;
  if (!parseNumber(value, &d)) {
    *why = "'" + std::string(value) + "' is not a number";
    return false;
  }
  if (!std::isfinite(d)) {
    *why = "the value is not finite";
    return false;
  }
  const bool below = k.lo_open ? !(d > k.lo) : !(d >= k.lo);
  if (below || d > k.hi) {
    std::ostringstream r;
    r << "the value must be in " << (k.lo_open ? "(" : "[") << k.lo << ", ";
    if (k.hi >= kInf) r << "inf)";
    else r << k.hi << "]";
    *why = r.str();
    return false;
  }
  if (k.kind != Kind::kReal && std::floor(d) != d) {
    *why = "the value must be a whole number";
    return false;
  }
  switch (k.kind) {
    case Kind::kReal:
      if (k.real) p.*k.real = float(d);
      else if (k.nested_real) *k.nested_real(p) = float(d);
      else *k.nested_double(p) = d;
      break;
    case Kind::kInt:
      if (k.integer) p.*k.integer = int(d);
      else *k.nested_int(p) = int(d);
      break;
    case Kind::kInt64:
      *k.nested_int64(p) = std::int64_t(d);
      break;
    case Kind::kMethod:
      break;
  }
  return true;
}

}  // namespace

bool parseEngineConfig(std::string_view text, const std::string& name, P* params,
                       std::string* error) {
  int n_keys = 0;
  const Key* table = keys(&n_keys);
  P p = *params;
  bool seen[kMaxKeys] = {};
  int line_no = 0;
  auto fail = [&](const std::string& why) {
    *error = name + ":" + std::to_string(line_no) + ": " + why;
    return false;
  };
  std::size_t pos = 0;
  while (pos < text.size()) {
    ++line_no;
    const std::size_t nl = text.find('\n', pos);
    const std::size_t end = nl == std::string_view::npos ? text.size() : nl;
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos)
      line = line.substr(0, hash);
    line = trim(line);
    if (line.empty()) continue;
    const std::size_t eq = line.find('=');
    if (eq == std::string_view::npos) return fail("expected 'key = value'");
    const std::string_view key = trim(line.substr(0, eq));
    const std::string_view value = trim(line.substr(eq + 1));
    int found = -1;
    for (int i = 0; i < n_keys; ++i)
      if (key == table[i].name) found = i;
    if (found < 0) return fail("unknown key '" + std::string(key) + "'");
    if (seen[found]) return fail("key '" + std::string(key) + "' given twice");
    seen[found] = true;
    std::string why;
    if (!apply(table[found], value, p, &why)) return fail(std::string(key) + ": " + why);
  }
  *params = p;
  return true;
}

bool readEngineConfig(const std::string& path, P* params, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = path + ": cannot open the file";
    return false;
  }
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) {
    *error = path + ": read error";
    return false;
  }
  return parseEngineConfig(buf.str(), path, params, error);
}

void writeEngineConfig(std::FILE* out, const P& params) {
  int n_keys = 0;
  const Key* table = keys(&n_keys);
  P p = params;  // the accessors take a mutable reference
  for (int i = 0; i < n_keys; ++i) {
    const Key& k = table[i];
    switch (k.kind) {
      case Kind::kMethod:
        std::fprintf(out, "%s = %s\n", k.name, toString(p.validator));
        break;
      case Kind::kReal:
        if (k.real) std::fprintf(out, "%s = %.9g\n", k.name, double(p.*k.real));
        else if (k.nested_real) std::fprintf(out, "%s = %.9g\n", k.name, double(*k.nested_real(p)));
        else std::fprintf(out, "%s = %.17g\n", k.name, *k.nested_double(p));
        break;
      case Kind::kInt:
        std::fprintf(out, "%s = %d\n", k.name, k.integer ? p.*k.integer : *k.nested_int(p));
        break;
      case Kind::kInt64:
        std::fprintf(out, "%s = %lld\n", k.name, static_cast<long long>(*k.nested_int64(p)));
        break;
    }
  }
}

}  // namespace didslam::tool
