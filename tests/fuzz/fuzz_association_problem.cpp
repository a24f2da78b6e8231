// Fuzzes the tool's association-problem parser
// (examples/tool/association_problem.hpp); valid problems must have the
// documented sizes, and formatting one must parse back to the same numbers.
#include "association_problem.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  constexpr int kCapacity = 8;
  const auto problems = didslam::tool::parseAssociationProblems(text, kCapacity);
  for (const auto& p : problems) {
    if (!p.valid) continue;
    if (p.m < 0 || p.m > kCapacity || p.g.size() != std::size_t(2 * p.m) ||
        p.S.size() != std::size_t(4 * p.m * p.m))
      std::abort();
    const std::string again = didslam::tool::formatAssociationProblem(p.m, p.g.data(), p.S.data());
    const auto back = didslam::tool::parseAssociationProblems(again, kCapacity);
    if (back.size() != 1 || !back[0].valid || back[0].g != p.g || back[0].S != p.S) std::abort();
  }
  return 0;
}
