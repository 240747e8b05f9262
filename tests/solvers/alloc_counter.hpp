#pragma once
#include <atomic>

namespace ocelot::test {
// Heap allocations through operator new in this process so far.
long allocationCount();
}  // namespace ocelot::test
