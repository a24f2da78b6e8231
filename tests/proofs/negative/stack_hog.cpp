// Negative control for the stack-budget check: one frame over 16 KiB and one
// unbounded frame, so check_stack_usage.cmake must report both. Built into
// its own object library and never linked into anything.
#include <cstddef>

namespace didslam_negative {

// Keeps the buffer alive so the frame is not optimised away.
static inline void keep(void* p) { asm volatile("" : : "g"(p) : "memory"); }

int bigFrame(int i) {
  volatile char buffer[20000];
  buffer[i] = 1;
  return buffer[i / 2];
}

int unboundedFrame(std::size_t n) {
  char* p = static_cast<char*>(__builtin_alloca(n));
  keep(p);
  return p[0];
}

}  // namespace didslam_negative
