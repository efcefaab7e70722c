#pragma once
// Counts global operator new calls so a test can prove a call allocates nothing.
// The replacement operators live in alloc_counter.cpp (one definition per binary).
#include <atomic>
#include <cstddef>

namespace hil::test {
std::size_t allocation_count();
}  // namespace hil::test
