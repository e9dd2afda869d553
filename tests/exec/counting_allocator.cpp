// Replaces the global operator new of the executable it is linked into with one that counts,
// when armed, how often it is called. In a file of its own, so the compiler cannot see through it.
#include "counting_allocator.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<bool> armed{false};
std::atomic<long> count{0};
}  // namespace

namespace taskmatrix::test {
void count_allocations(bool on) noexcept { armed.store(on, std::memory_order_relaxed); }
long allocations() noexcept { return count.load(); }
void reset_allocations() noexcept { count = 0; }
}  // namespace taskmatrix::test

// A place for a debugger's breakpoint: `break taskmatrix_counted_allocation` shows who allocated.
extern "C" __attribute__((noinline)) void taskmatrix_counted_allocation() { asm volatile(""); }

void* operator new(std::size_t size) {
  if (armed.load(std::memory_order_relaxed)) {
    count.fetch_add(1, std::memory_order_relaxed);
    taskmatrix_counted_allocation();
  }
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return operator new(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return operator new(size, std::nothrow); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
