#include "counting_allocator.h"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
thread_local bool g_armed = false;  // per thread: only the watched thread counts
std::atomic<long> g_allocations{0};
}  // namespace

// The replacements pair malloc with free; inlined at -O2 (the sanitizer build), GCC 12 sees a
// new-expression's pointer reach free() and warns of a mismatch that is the point here.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t n) {
  if (g_armed) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace seactl::test {

CountAllocations::CountAllocations() {
  g_allocations = 0;
  g_armed = true;
}
CountAllocations::~CountAllocations() { g_armed = false; }
long CountAllocations::count() const { return g_allocations.load(); }

}  // namespace seactl::test
