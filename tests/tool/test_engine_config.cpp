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

TEST_CASE("validator = onepoint selects 1-point RANSAC") {
  EngineParams<float> p;
  std::string error;
  REQUIRE(parseEngineConfig("validator = onepoint\n", "onepoint.conf", &p, &error));
  CHECK(p.validator == ValidationMethod::kOnePointRansac);
  CHECK(EngineParams<float>{}.validator == ValidationMethod::kHohct);  // the default is unchanged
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

TEST_CASE("a missing file is an error naming it") {
  EngineParams<float> p;
  std::string error;
  CHECK_FALSE(readEngineConfig("/nonexistent/didslam.conf", &p, &error));
  CHECK(error.find("/nonexistent/didslam.conf") == 0);
}
