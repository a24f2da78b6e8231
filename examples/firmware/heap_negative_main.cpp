// Negative control of the heap stub (heap_stub.cmake): a firmware image that
// allocates through each entry point the stub must reject. Its link must
// fail naming every one of them; the test firmware_<core>_heap_stub_negative_control
// builds it and checks that it does.
#include <cstddef>
#include <cstdlib>
#include <new>
#include <reent.h>

extern "C" void* _sbrk(std::ptrdiff_t increment);

// volatile: the calls cannot be folded away, whatever the optimiser knows
// about malloc.
volatile std::size_t g_bytes = 64;
void* volatile g_sink = nullptr;

int main() {
  g_sink = std::malloc(g_bytes);
  g_sink = _malloc_r(_REENT, g_bytes);
  g_sink = _sbrk(static_cast<std::ptrdiff_t>(g_bytes));
  g_sink = ::operator new(g_bytes);
  g_sink = ::operator new(g_bytes, std::nothrow);
  g_sink = new (std::nothrow) char[g_bytes];
  return 0;
}
