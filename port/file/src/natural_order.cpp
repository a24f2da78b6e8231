// Natural order of file names (dataset.hpp): frame2.png before frame10.png.
#include <didslam/file/dataset.hpp>

namespace didslam::file {
namespace {
bool isDigit(char c) { return c >= '0' && c <= '9'; }
}  // namespace

bool naturalLess(std::string_view a, std::string_view b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (isDigit(a[i]) && isDigit(b[j])) {
      // Compare the digit runs by value: skip leading zeros, then the longer
      // run is larger, else the first differing digit decides. Values of any
      // length work (no integer conversion).
      std::size_t ai = i, bj = j;
      while (ai < a.size() && a[ai] == '0') ++ai;
      while (bj < b.size() && b[bj] == '0') ++bj;
      std::size_t ae = ai, be = bj;
      while (ae < a.size() && isDigit(a[ae])) ++ae;
      while (be < b.size() && isDigit(b[be])) ++be;
      if (ae - ai != be - bj) return ae - ai < be - bj;
      for (std::size_t k = 0; k < ae - ai; ++k)
        if (a[ai + k] != b[bj + k]) return a[ai + k] < b[bj + k];
      // Equal values: fewer leading zeros first ("1" < "01"), so the order is total.
      if (ai - i != bj - j) return ai - i < bj - j;
      i = ae;
      j = be;
      continue;
    }
    if (a[i] != b[j]) return static_cast<unsigned char>(a[i]) < static_cast<unsigned char>(b[j]);
    ++i;
    ++j;
  }
  return a.size() - i < b.size() - j;
}

}  // namespace didslam::file
