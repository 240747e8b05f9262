#pragma once
// Counts heap allocations in a test binary that links malloc_interposer.cpp:
// it replaces malloc and friends, so operator new, Eigen and C libraries inside
// plugin modules are all seen. Set g_counting around the code under test.
#include <atomic>

namespace ocelot::test {
extern std::atomic<bool> g_counting;
extern std::atomic<long> g_allocations;
}  // namespace ocelot::test
