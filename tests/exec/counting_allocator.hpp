#pragma once
// A global operator new that counts calls while armed (tests/exec/counting_allocator.cpp).

namespace taskmatrix::test {
/// Arms (true) or disarms the count.
void count_allocations(bool on) noexcept;
/// Calls counted so far.
long allocations() noexcept;
/// Sets the count back to zero.
void reset_allocations() noexcept;
}  // namespace taskmatrix::test
