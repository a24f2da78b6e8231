// Control case for the allocation counter: an allocation through each counted
// entry point must raise the count, and a region that allocates nothing must
// read 0. Without this, a counter that silently stopped counting would make
// every "0 allocations" test pass.
#include <doctest/doctest.h>

#include <cstdint>
#include <cstdlib>
#include <malloc.h>
#include <new>

#include "support/alloc_counter.hpp"

using didslam::test::allocationCount;

namespace {
// Makes the pointer escape so the compiler cannot elide the allocation.
inline void escape(void* p) { asm volatile("" : : "g"(p) : "memory"); }

struct alignas(64) OverAligned {
  unsigned char bytes[64];
};
}  // namespace

TEST_CASE("a region without allocations reads 0") {
  const unsigned long before = allocationCount();
  volatile int sum = 0;
  for (int i = 0; i < 1000; ++i) sum = sum + i;
  const unsigned long after = allocationCount();
  CHECK(after - before == 0);
  CHECK(sum == 499500);
}

TEST_CASE("every C allocation entry point is counted") {
  unsigned long before = 0;

  SUBCASE("malloc") {
    before = allocationCount();
    void* p = std::malloc(24);
    escape(p);
    CHECK(allocationCount() - before == 1);
    std::free(p);
  }
  SUBCASE("calloc") {
    before = allocationCount();
    void* p = std::calloc(3, 8);
    escape(p);
    CHECK(allocationCount() - before == 1);
    std::free(p);
  }
  SUBCASE("realloc") {
    void* p = std::malloc(8);
    escape(p);
    before = allocationCount();
    p = std::realloc(p, 4096);
    escape(p);
    CHECK(allocationCount() - before == 1);
    std::free(p);
  }
  SUBCASE("aligned_alloc") {
    before = allocationCount();
    void* p = std::aligned_alloc(64, 128);
    escape(p);
    CHECK(allocationCount() - before == 1);
    CHECK(reinterpret_cast<std::uintptr_t>(p) % 64 == 0);
    std::free(p);
  }
  SUBCASE("posix_memalign") {
    void* p = nullptr;
    before = allocationCount();
    const int rc = posix_memalign(&p, 32, 100);
    escape(p);
    CHECK(rc == 0);
    CHECK(allocationCount() - before == 1);
    CHECK(reinterpret_cast<std::uintptr_t>(p) % 32 == 0);
    std::free(p);
  }
  SUBCASE("memalign") {
    before = allocationCount();
    void* p = memalign(16, 40);
    escape(p);
    CHECK(allocationCount() - before == 1);
    std::free(p);
  }
  SUBCASE("valloc") {
    before = allocationCount();
    void* p = valloc(40);
    escape(p);
    CHECK(allocationCount() - before == 1);
    std::free(p);
  }
}

TEST_CASE("every operator new form is counted") {
  unsigned long before = 0;

  SUBCASE("new") {
    before = allocationCount();
    int* p = new int(7);
    escape(p);
    CHECK(allocationCount() - before == 1);
    delete p;
  }
  SUBCASE("new[]") {
    before = allocationCount();
    int* p = new int[17];
    escape(p);
    CHECK(allocationCount() - before == 1);
    delete[] p;
  }
  SUBCASE("aligned new") {
    before = allocationCount();
    auto* p = new OverAligned;
    escape(p);
    CHECK(allocationCount() - before == 1);
    CHECK(reinterpret_cast<std::uintptr_t>(p) % 64 == 0);
    delete p;
  }
  SUBCASE("aligned new[]") {
    before = allocationCount();
    auto* p = new OverAligned[3];
    escape(p);
    CHECK(allocationCount() - before == 1);
    delete[] p;
  }
  SUBCASE("nothrow new") {
    before = allocationCount();
    int* p = new (std::nothrow) int(3);
    escape(p);
    CHECK(p != nullptr);
    CHECK(allocationCount() - before == 1);
    delete p;
  }
  SUBCASE("nothrow new[]") {
    before = allocationCount();
    int* p = new (std::nothrow) int[5];
    escape(p);
    CHECK(allocationCount() - before == 1);
    delete[] p;
  }
  SUBCASE("aligned nothrow new") {
    before = allocationCount();
    auto* p = new (std::nothrow) OverAligned;
    escape(p);
    CHECK(allocationCount() - before == 1);
    delete p;
  }
  SUBCASE("explicit ::operator new") {
    before = allocationCount();
    void* p = ::operator new(100);
    escape(p);
    CHECK(allocationCount() - before == 1);
    ::operator delete(p);
  }
}
