// Replacement allocator that counts (see alloc_counter.hpp).
//
// Kept in its own translation unit on purpose: GCC treats malloc as a builtin
// and may fold or drop calls it can see, so the code that is measured must
// not see these definitions. The real work is forwarded to glibc's exported
// __libc_* entry points, which exist on x86-64, armhf and arm64 glibc and,
// unlike dlsym(RTLD_NEXT, ...), never allocate themselves.
#include "support/alloc_counter.hpp"

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <malloc.h>
#include <new>

#if !defined(__GLIBC__)
#error "the allocation counter forwards to glibc's __libc_* allocator"
#endif

extern "C" {
void* __libc_malloc(std::size_t size) noexcept;
void* __libc_calloc(std::size_t count, std::size_t size) noexcept;
void* __libc_realloc(void* ptr, std::size_t size) noexcept;
void* __libc_memalign(std::size_t alignment, std::size_t size) noexcept;
void* __libc_valloc(std::size_t size) noexcept;
void* __libc_pvalloc(std::size_t size) noexcept;
void __libc_free(void* ptr) noexcept;
}

namespace {

// Constant-initialised, so it is valid before any static constructor runs
// (the C++ runtime allocates during start-up).
std::atomic<unsigned long> g_allocations{0};

inline void countOne() noexcept { g_allocations.fetch_add(1, std::memory_order_relaxed); }

inline bool isPowerOfTwo(std::size_t x) noexcept { return x != 0 && (x & (x - 1)) == 0; }

// operator new semantics: retry through the new-handler, throw when none.
void* newImpl(std::size_t size) {
  countOne();
  if (size == 0) size = 1;
  for (;;) {
    if (void* p = __libc_malloc(size)) return p;
    std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}

void* newAlignedImpl(std::size_t size, std::align_val_t al) {
  countOne();
  std::size_t alignment = static_cast<std::size_t>(al);
  if (alignment < sizeof(void*)) alignment = sizeof(void*);
  if (size == 0) size = 1;
  for (;;) {
    if (void* p = __libc_memalign(alignment, size)) return p;
    std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}

}  // namespace

namespace didslam::test {
unsigned long allocationCount() { return g_allocations.load(std::memory_order_relaxed); }
}  // namespace didslam::test

// ---- C allocator -----------------------------------------------------------
extern "C" {

void* malloc(std::size_t size) noexcept {
  countOne();
  return __libc_malloc(size);
}

void* calloc(std::size_t count, std::size_t size) noexcept {
  countOne();
  return __libc_calloc(count, size);
}

void* realloc(void* ptr, std::size_t size) noexcept {
  countOne();
  return __libc_realloc(ptr, size);
}

void* reallocarray(void* ptr, std::size_t count, std::size_t size) noexcept {
  countOne();
  std::size_t bytes = 0;
  if (__builtin_mul_overflow(count, size, &bytes)) {
    errno = ENOMEM;
    return nullptr;
  }
  return __libc_realloc(ptr, bytes);
}

void* memalign(std::size_t alignment, std::size_t size) noexcept {
  countOne();
  return __libc_memalign(alignment, size);
}

void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  countOne();
  if (!isPowerOfTwo(alignment)) {
    errno = EINVAL;
    return nullptr;
  }
  return __libc_memalign(alignment, size);
}

int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  countOne();
  if (!isPowerOfTwo(alignment) || alignment % sizeof(void*) != 0) return EINVAL;
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}

void* valloc(std::size_t size) noexcept {
  countOne();
  return __libc_valloc(size);
}

void* pvalloc(std::size_t size) noexcept {
  countOne();
  return __libc_pvalloc(size);
}

void free(void* ptr) noexcept { __libc_free(ptr); }

}  // extern "C"

// ---- operator new / delete, every replaceable form ---------------------------
void* operator new(std::size_t size) { return newImpl(size); }
void* operator new[](std::size_t size) { return newImpl(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return newImpl(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return newImpl(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t size, std::align_val_t al) { return newAlignedImpl(size, al); }
void* operator new[](std::size_t size, std::align_val_t al) { return newAlignedImpl(size, al); }
void* operator new(std::size_t size, std::align_val_t al, const std::nothrow_t&) noexcept {
  try {
    return newAlignedImpl(size, al);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, std::align_val_t al, const std::nothrow_t&) noexcept {
  try {
    return newAlignedImpl(size, al);
  } catch (...) {
    return nullptr;
  }
}

void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
