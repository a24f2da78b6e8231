// Negative control for the link-level heap check: this file does everything
// the core must not do, so check_no_heap.cmake must report it. It is built
// into its own static library and never linked into anything.
#include <cstdlib>
#include <new>

namespace didslam_negative {

// Keeps a pointer alive so the compiler cannot elide new/delete pairs.
static inline void keep(void* p) { asm volatile("" : : "g"(p) : "memory"); }

struct alignas(64) Block {
  unsigned char bytes[64];
};

void* useCHeap(std::size_t n) {
  void* p = std::malloc(n);
  keep(p);
  p = std::realloc(p, 2 * n);
  keep(p);
  std::free(p);
  return std::calloc(n, 2);
}

int* useNew(int n) {
  int* one = new int(n);
  keep(one);
  delete one;
  Block* b = new Block;
  keep(b);
  delete b;
  return new int[static_cast<std::size_t>(n)];
}

void throwSomething(int n) {
  if (n < 0) throw n;
}

}  // namespace didslam_negative
