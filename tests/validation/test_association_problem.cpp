// The association-problem parser (examples/tool/association_problem.cpp):
// good blocks, every malformation with its index and line, recovery at the
// next block, and a bit-exact round trip through the writer.
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "association_problem.hpp"
#include "validation/problem_generator.hpp"

using didslam::tool::AssociationProblem;
using didslam::tool::formatAssociationProblem;
using didslam::tool::parseAssociationProblems;

TEST_CASE("a good block parses, S row-major to column-major") {
  const auto ps = parseAssociationProblems(
      "# header\nproblem 1 # m\ng 1.5 -2\nS 4 1\n 1 9\nend\n", 64);
  REQUIRE(ps.size() == 1);
  const AssociationProblem& p = ps[0];
  CHECK(p.valid);
  CHECK(p.index == 0);
  CHECK(p.line == 2);
  CHECK(p.m == 1);
  REQUIRE(p.g.size() == 2);
  CHECK(p.g[1] == -2.0);
  REQUIRE(p.S.size() == 4);
  CHECK(p.S[0] == 4.0);
  CHECK(p.S[3] == 9.0);
}

TEST_CASE("malformed blocks name index and line and the others still parse") {
  const std::string text =
      "problem 1\ng 1 2\nS 1 0 0 1\nend\n"       // 0 good (lines 1-4)
      "problem 1\ng 1\nS 1 0 0 1\nend\n"         // 1 g short (line 7)
      "problem 1\ng 1 2 3\nS 1 0 0 1\nend\n"     // 2 g long (line 10)
      "problem 1\ng 1 2\nS 1 0 0 1 5\nend\n"     // 3 S long (line 15)
      "problem 1\ng 1 nan\nS 1 0 0 1\nend\n"     // 4 non-finite (line 18)
      "problem x\ng 1 2\nS 1 0 0 1\nend\n"       // 5 bad m (line 21)
      "problem 99\ng\nS\nend\n"                  // 6 over capacity (line 25)
      "problem 1\ng 1 2\nS 1 0 0 1\n"            // 7 missing end (line 32)
      "problem 1\ng 1 2\nS 1 0 0 1\nend\n"       // 8 good
      "stray\n"                                  // outside a block (line 36)
      "problem 1\ng 1 2\nS 1 0 0 1";             // 9 missing end at EOF (line 39)
  const auto ps = parseAssociationProblems(text, 64);
  REQUIRE(ps.size() == 11);
  CHECK(ps[0].valid);
  struct Want {
    int index, line;
    const char* words;
  };
  const Want bad[] = {{1, 7, "1 of 2"}, {2, 10, "more than 2"}, {3, 15, "more than 4"},
                      {4, 18, "non-finite"}, {5, 21, "not a non-negative integer"},
                      {6, 25, "exceeds the capacity"}, {7, 32, "missing 'end'"}};
  for (int k = 0; k < 7; ++k) {
    const AssociationProblem& p = ps[1 + k];
    CHECK_FALSE(p.valid);
    CHECK(p.index == bad[k].index);
    CHECK_MESSAGE(p.error_line == bad[k].line, p.error);
    CHECK_MESSAGE(p.error.find(bad[k].words) != std::string::npos, p.error);
    CHECK(p.g.empty());  // nothing partial
  }
  CHECK(ps[8].valid);
  CHECK(ps[8].index == 8);
  CHECK_FALSE(ps[9].valid);
  CHECK(ps[9].index == -1);
  CHECK(ps[9].error_line == 36);
  CHECK_FALSE(ps[10].valid);
  CHECK(ps[10].index == 9);
  CHECK(ps[10].error.find("end of file") != std::string::npos);
}

TEST_CASE("asymmetric S is rejected at its line") {
  const auto ps = parseAssociationProblems("problem 1\ng 0 0\nS 1 0.5\n0.25 1\nend\n", 64);
  REQUIRE(ps.size() == 1);
  CHECK_FALSE(ps[0].valid);
  CHECK(ps[0].error_line == 3);
  CHECK(ps[0].error.find("not symmetric") != std::string::npos);
}

TEST_CASE("writer and parser round-trip bit-exactly") {
  didslam::test::ProblemRng rng(8);
  for (int m : {0, 1, 5, 64}) {
    const auto gp = didslam::test::generateProblem(rng, m, m / 3);
    const std::string text = formatAssociationProblem(m, gp.g.data(), gp.S.data());
    const auto ps = parseAssociationProblems("# written\n" + text + text, 64);
    REQUIRE(ps.size() == 2);
    for (const auto& p : ps) {
      REQUIRE(p.valid);
      CHECK(p.m == m);
      bool same = true;
      for (int i = 0; i < 2 * m; ++i) same = same && p.g[i] == gp.g(i);
      for (int i = 0; i < 4 * m * m; ++i) same = same && p.S[i] == gp.S.data()[i];
      CHECK(same);
    }
    CHECK(ps[1].index == 1);
  }
}
