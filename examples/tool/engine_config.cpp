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
  // The field, by kind (nullptr where not that kind). Accessors rather than
  // member pointers: a member pointer cannot name a member of a member.
  float* (*real)(P&);
  int* (*integer)(P&);
  double* (*real64)(P&);
  std::int64_t* (*int64)(P&);
};

constexpr double kInf = 1e300;
constexpr int kMaxKeys = 64;

Key real(const char* n, float* (*f)(P&), double lo, double hi, bool open) {
  return Key{n, Kind::kReal, lo, hi, open, f, nullptr, nullptr, nullptr};
}
Key real64(const char* n, double* (*f)(P&), double lo, double hi, bool open) {
  return Key{n, Kind::kReal, lo, hi, open, nullptr, nullptr, f, nullptr};
}
Key integer(const char* n, int* (*f)(P&), double lo, double hi) {
  return Key{n, Kind::kInt, lo, hi, false, nullptr, f, nullptr, nullptr};
}
Key int64(const char* n, std::int64_t* (*f)(P&), double lo, double hi) {
  return Key{n, Kind::kInt64, lo, hi, false, nullptr, nullptr, nullptr, f};
}

// The key of a field is its path in EngineParams.
#define DIDSLAM_FIELD(path) #path, [](P& p) { return &p.path; }

const Key* keys(int* count) {
  static const Key table[] = {
      real(DIDSLAM_FIELD(sigma_a), 0, kInf, true),
      real(DIDSLAM_FIELD(sigma_alpha), 0, kInf, true),
      real(DIDSLAM_FIELD(sigma_px), 0, kInf, true),
      real(DIDSLAM_FIELD(noise_memory), 0, 1, false),
      real(DIDSLAM_FIELD(noise_max_factor), 1, kInf, false),
      real(DIDSLAM_FIELD(widen_match_fraction), 0, 1, false),
      real(DIDSLAM_FIELD(widen_noise_factor), 1, kInf, false),
      real(DIDSLAM_FIELD(sigma_r0), 0, kInf, true),
      real(DIDSLAM_FIELD(sigma_q0), 0, kInf, true),
      real(DIDSLAM_FIELD(sigma_v0), 0, kInf, true),
      real(DIDSLAM_FIELD(sigma_w0), 0, kInf, true),
      real(DIDSLAM_FIELD(sigma_reference_m), 0, kInf, true),
      real(DIDSLAM_FIELD(search.chi2_gate), 0, kInf, true),
      real(DIDSLAM_FIELD(search.n_sigma), 0, kInf, true),
      real(DIDSLAM_FIELD(search.max_search_area_px), 0, kInf, true),
      int64(DIDSLAM_FIELD(search.budget_windows), 1, 1e15),
      real(DIDSLAM_FIELD(search.tau_ncc), -1, 1, false),
      Key{"validator", Kind::kMethod, 0, 0, false, nullptr, nullptr, nullptr, nullptr},
      real64(DIDSLAM_FIELD(validation.confidence), 0, 1, true),
      integer(DIDSLAM_FIELD(validation.max_rejected), 0, kMaxRejectDepth),
      int64(DIDSLAM_FIELD(validation.hypothesis_budget), 1, 1e15),
      int64(DIDSLAM_FIELD(validation.node_budget), 1, 1e15),
      real(DIDSLAM_FIELD(alpha_min), 0, 3.14159265358979, true),
      real(DIDSLAM_FIELD(b_min), 0, kInf, false),
      real(DIDSLAM_FIELD(promotion_sigma_ratio), 0, kInf, false),
      real(DIDSLAM_FIELD(promotion_track_px), 0, kInf, false),
      integer(DIDSLAM_FIELD(pose_clones), 0, 1000000),
      real(DIDSLAM_FIELD(candidate_wait_s), 0, kInf, true),
      real(DIDSLAM_FIELD(depth_prior_m), 0, kInf, true),
      real(DIDSLAM_FIELD(rho_prior_ratio), 0, kInf, true),
      integer(DIDSLAM_FIELD(track.half_window_px), 1, 1000),
      real(DIDSLAM_FIELD(track.min_depth_m), 0, kInf, true),
      real(DIDSLAM_FIELD(track.tau_ncc), -1, 1, false),
      integer(DIDSLAM_FIELD(candidate_max_age), 1, 1000000),
      integer(DIDSLAM_FIELD(max_promotions_per_frame), 0, 1000000),
      integer(DIDSLAM_FIELD(min_features_on_screen), 0, 1000000),
      integer(DIDSLAM_FIELD(detector.cell_size_px), 1, 100000),
      real(DIDSLAM_FIELD(detector.min_score), 0, kInf, false),
      integer(DIDSLAM_FIELD(detector.max_cells_per_call), 1, 1000000),
      integer(DIDSLAM_FIELD(age_max), 1, 1000000),
      integer(DIDSLAM_FIELD(reject_max), 1, 1000000),
      real(DIDSLAM_FIELD(max_gap_s), 0, kInf, true),
      integer(DIDSLAM_FIELD(lost_frames), 1, 1000000),
      integer(DIDSLAM_FIELD(lost_unseen_frames), 1, 1000000),
      real(DIDSLAM_FIELD(lost_sigma_px), 0, kInf, true),
      real(DIDSLAM_FIELD(lost_sigma_growth), 1, kInf, true),
      real(DIDSLAM_FIELD(min_support_fraction), 0, 1, false),
      integer(DIDSLAM_FIELD(min_predicted_for_support), 1, 1000000),
      real(DIDSLAM_FIELD(relocalisation.max_relative_sigma), 0, kInf, true),
      real(DIDSLAM_FIELD(relocalisation.min_zncc), -1, 1, false),
      real(DIDSLAM_FIELD(relocalisation.near_radius_px), 0, kInf, true),
      integer(DIDSLAM_FIELD(relocalisation.ransac_iterations), 1, 1000000),
      real(DIDSLAM_FIELD(relocalisation.inlier_px), 0, kInf, true),
      integer(DIDSLAM_FIELD(relocalisation.min_inliers), 5, kPnPMaxPoints),
      real(DIDSLAM_FIELD(relocalisation.min_verified_fraction), 0, 1, false),
  };
  static_assert(sizeof table / sizeof table[0] <= kMaxKeys, "seen[] holds every key");
  *count = int(sizeof table / sizeof table[0]);
  return table;
}

#undef DIDSLAM_FIELD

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
      if (k.real) *k.real(p) = float(d);
      else *k.real64(p) = d;
      break;
    case Kind::kInt:
      *k.integer(p) = int(d);
      break;
    case Kind::kInt64:
      *k.int64(p) = std::int64_t(d);
      break;
    case Kind::kMethod:
      break;
  }
  return true;
}

}  // namespace

const RenamedKey* renamedEngineConfigKeys(int* count) {
  static const RenamedKey table[] = {
      {"chi2_search", "search.chi2_gate"},
      {"n_sigma", "search.n_sigma"},
      {"max_search_area_px", "search.max_search_area_px"},
      {"search_budget_windows", "search.budget_windows"},
      {"tau_ncc", "search.tau_ncc"},
      {"track_half_window_px", "track.half_window_px"},
      {"candidate_min_depth_m", "track.min_depth_m"},
      {"tau_track", "track.tau_ncc"},
  };
  *count = int(sizeof table / sizeof table[0]);
  return table;
}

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
    if (found < 0) {
      int n_renamed = 0;
      const RenamedKey* renamed = renamedEngineConfigKeys(&n_renamed);
      for (int i = 0; i < n_renamed; ++i)
        if (key == renamed[i].old_key)
          return fail("'" + std::string(key) + "' was renamed '" + renamed[i].new_key + "'");
      return fail("unknown key '" + std::string(key) + "'");
    }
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
        if (k.real) std::fprintf(out, "%s = %.9g\n", k.name, double(*k.real(p)));
        else std::fprintf(out, "%s = %.17g\n", k.name, *k.real64(p));
        break;
      case Kind::kInt:
        std::fprintf(out, "%s = %d\n", k.name, *k.integer(p));
        break;
      case Kind::kInt64:
        std::fprintf(out, "%s = %lld\n", k.name, static_cast<long long>(*k.int64(p)));
        break;
    }
  }
}

}  // namespace didslam::tool
