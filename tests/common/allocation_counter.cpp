// The counting operator new and delete of allocation_counter.hpp. Every form is replaced, so that
// a pointer from any `new` is freed by the matching `delete` (the array and sized forms included).

#include "allocation_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> g_allocations{0};

void* CountedMalloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
}  // namespace

namespace gaitgen::testing {
long AllocationCount() { return g_allocations.load(std::memory_order_relaxed); }
void CountAllocation() { g_allocations.fetch_add(1, std::memory_order_relaxed); }
}  // namespace gaitgen::testing

void* operator new(std::size_t size) { return CountedMalloc(size); }
void* operator new[](std::size_t size) { return CountedMalloc(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t /*size*/) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t /*size*/) noexcept { std::free(p); }
