// The --config format of `didslam run` (examples/tool/engine_config.hpp):
// every key round-trips, and each kind of bad line is an error naming it,
// with the parameters left as they were.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "engine_config.hpp"

using namespace didslam;
using namespace didslam::tool;

namespace {

std::string written(const EngineParams<float>& p) {
  char* buf = nullptr;
  std::size_t size = 0;
  std::FILE* f = open_memstream(&buf, &size);
  writeEngineConfig(f, p);
  std::fclose(f);
  std::string s(buf, size);
  std::free(buf);
  return s;
}

bool sameBytes(const EngineParams<float>& a, const EngineParams<float>& b) {
  return written(a) == written(b);
}

}  // namespace

TEST_CASE("every key written is read back to the same value") {
  EngineParams<float> p;
  p.sigma_a = 3.5f;
  p.sigma_alpha = 4.25f;
  p.b_min = 0.03f;
  p.search.tau_ncc = 0.75f;
  p.track.min_depth_m = 0.5f;
  p.search.budget_windows = 12345;
  p.validator = ValidationMethod::kJcbb;
  p.validation.hypothesis_budget = 123456789012LL;
  p.detector.cell_size_px = 17;
  p.lost_frames = 9;
  const std::string text = written(p);
  CHECK(text.find("sigma_a = ") != std::string::npos);
  CHECK(text.find("validator = jcbb") != std::string::npos);
  EngineParams<float> q;
  std::string error;
  REQUIRE_MESSAGE(parseEngineConfig(text, "round.conf", &q, &error), error);
  CHECK(q.sigma_a == 3.5f);
  CHECK(q.sigma_alpha == 4.25f);
  CHECK(q.b_min == 0.03f);
  CHECK(q.search.tau_ncc == 0.75f);
  CHECK(q.track.min_depth_m == 0.5f);
  CHECK(q.search.budget_windows == 12345);
  CHECK(q.validator == ValidationMethod::kJcbb);
  CHECK(q.validation.hypothesis_budget == 123456789012LL);
  CHECK(q.detector.cell_size_px == 17);
  CHECK(q.lost_frames == 9);
  CHECK(sameBytes(p, q));
}

TEST_CASE("comments, blank lines and spacing; unset keys keep their values") {
  EngineParams<float> p;
  p.sigma_px = 2.0f;
  std::string error;
  REQUIRE(parseEngineConfig("# a comment\n\n  b_min=0.05   # trailing\n\tvalidator = none\r\n",
                            "ok.conf", &p, &error));
  CHECK(p.b_min == 0.05f);
  CHECK(p.validator == ValidationMethod::kNone);
  CHECK(p.sigma_px == 2.0f);
}

TEST_CASE("validator = hohct selects HOHCT over the 1-point RANSAC default") {
  EngineParams<float> p;
  CHECK(p.validator == ValidationMethod::kOnePointRansac);  // the library default
  std::string error;
  REQUIRE(parseEngineConfig("validator = hohct\n", "hohct.conf", &p, &error));
  CHECK(p.validator == ValidationMethod::kHohct);
  REQUIRE(parseEngineConfig("validator = onepoint\n", "onepoint.conf", &p, &error));
  CHECK(p.validator == ValidationMethod::kOnePointRansac);
}

TEST_CASE("each bad line is an error naming file and line, and nothing is applied") {
  struct Case {
    const char* text;
    int line;
    const char* says;
  };
  const Case cases[] = {
      {"b_min = 0.05\nno_such_key = 1\n", 2, "no_such_key"},
      {"b_min = 0.05\nb_min = 0.06\n", 2, "b_min"},
      {"sigma_a = fast\n", 1, "sigma_a"},
      {"sigma_a = nan\n", 1, "sigma_a"},
      {"sigma_a = inf\n", 1, "sigma_a"},
      {"sigma_a = -1\n", 1, "sigma_a"},
      {"sigma_a = 0\n", 1, "sigma_a"},
      {"\n\nsearch.tau_ncc = 1.5\n", 3, "search.tau_ncc"},
      {"track.half_window_px = 0\n", 1, "track.half_window_px"},
      {"validator = ransac\n", 1, "validator"},
      {"age_max = 2.5\n", 1, "age_max"},
      {"sigma_a 3\n", 1, ""},
      {"= 3\n", 1, ""},
      {"sigma_a =\n", 1, "sigma_a"},
      {"sigma_a = 1e999\n", 1, "sigma_a"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.text);
    EngineParams<float> p;
    p.b_min = 0.123f;
    const EngineParams<float> before = p;
    std::string error;
    CHECK_FALSE(parseEngineConfig(c.text, "bad.conf", &p, &error));
    const std::string prefix = "bad.conf:" + std::to_string(c.line) + ": ";
    CHECK_MESSAGE(error.rfind(prefix, 0) == 0, error);
    CHECK_MESSAGE(error.find(c.says) != std::string::npos, error);
    CHECK(error.find('\n') == std::string::npos);
    CHECK(sameBytes(p, before));
  }
}

TEST_CASE("every key written parses back, alone, to the value written") {
  // Non-default values where a key's range allows, so a key that parsed
  // into the wrong field would show.
  EngineParams<float> p;
  p.sigma_a = 3.5f;
  p.search.chi2_gate = 7.5f;
  p.search.n_sigma = 2.5f;
  p.search.max_search_area_px = 700.0f;
  p.track.half_window_px = 6;
  p.track.tau_ncc = 0.9f;
  p.detector.min_score = 30.0f;
  p.validation.max_rejected = 5;
  const std::string text = written(p);
  int lines = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t nl = text.find('\n', pos);
    REQUIRE(nl != std::string::npos);
    const std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++lines;
    CAPTURE(line);
    EngineParams<float> q;
    std::string error;
    REQUIRE_MESSAGE(parseEngineConfig(line, "one.conf", &q, &error), error);
    // The line's key set in q, the others at their defaults: q writes the
    // same line for that key.
    CHECK(("\n" + written(q)).find("\n" + line + "\n") != std::string::npos);
  }
  CHECK(lines >= 36);
  CHECK(text.find("search.tau_ncc = ") != std::string::npos);
  CHECK(text.find("track.half_window_px = 6\n") != std::string::npos);
  CHECK(text.find("tau_track") == std::string::npos);
  EngineParams<float> all;
  std::string error;
  REQUIRE_MESSAGE(parseEngineConfig(text, "all.conf", &all, &error), error);
  CHECK(sameBytes(all, p));
}

TEST_CASE("the engine's search and tracking defaults") {
  // EngineParams sets them by position (engine_params.hpp); these are the
  // values it had as flat fields.
  const EngineParams<float> p;
  CHECK(p.search.chi2_gate == 5.991f);
  CHECK(p.search.n_sigma == 3.0f);
  CHECK(p.search.max_search_area_px == 900.0f);
  CHECK(p.search.budget_windows == 20000);
  CHECK(p.search.tau_ncc == 0.8f);
  CHECK(p.search.subpixel);
  CHECK(p.track.half_window_px == 4);
  CHECK(p.track.tau_ncc == 0.85f);
  CHECK(p.track.subpixel);
  CHECK(p.track.min_depth_m == 0.25f);
  const EngineParams<double> d;
  CHECK(d.search.chi2_gate == 5.991);
  CHECK(d.search.max_search_area_px == 900.0);
}

TEST_CASE("a key of an earlier version is an error naming its new key") {
  EngineParams<float> p;
  const EngineParams<float> before = p;
  std::string error;
  CHECK_FALSE(parseEngineConfig("b_min = 0.05\n\ntau_ncc = 0.7\n", "old.conf", &p, &error));
  CHECK(error == "old.conf:3: 'tau_ncc' was renamed 'search.tau_ncc'");
  CHECK_FALSE(parseEngineConfig("tau_track = 0.9\n", "old.conf", &p, &error));
  CHECK(error == "old.conf:1: 'tau_track' was renamed 'track.tau_ncc'");
  CHECK(sameBytes(p, before));
  // Every key of the earlier flat search and tracking fields, and each new
  // key takes the value the old one would have.
  int n = 0;
  const RenamedKey* renamed = renamedEngineConfigKeys(&n);
  CHECK(n == 8);
  const std::string all = written(p);
  for (int i = 0; i < n; ++i) {
    const std::string old_key = renamed[i].old_key;
    const std::string new_key = renamed[i].new_key;
    CAPTURE(old_key);
    CHECK_FALSE(parseEngineConfig(old_key + " = 1\n", "old.conf", &p, &error));
    CHECK(error == "old.conf:1: '" + old_key + "' was renamed '" + new_key + "'");
    CHECK(sameBytes(p, before));
    CHECK(("\n" + all).find("\n" + new_key + " = ") != std::string::npos);  // written
    EngineParams<float> q;
    REQUIRE_MESSAGE(parseEngineConfig(new_key + " = 1\n", "new.conf", &q, &error), error);
    CHECK(written(q).find("\n" + new_key + " = 1\n") != std::string::npos);
  }
}

TEST_CASE("a missing file is an error naming it") {
  EngineParams<float> p;
  std::string error;
  CHECK_FALSE(readEngineConfig("/nonexistent/didslam.conf", &p, &error));
  CHECK(error.find("/nonexistent/didslam.conf") == 0);
}
