// Counts heap allocations made by this process between start and stop (malloc and friends, hence new too).
#pragma once

#include <cstddef>

namespace rmpkit::test {

/// Starts counting every heap allocation of the process.
void startCountingAllocations();
/// Stops counting and returns how many allocations were made since the start.
std::size_t stopCountingAllocations();

}  // namespace rmpkit::test
