// Counts heap allocations made by this process between start and stop (malloc and friends, hence new too).
#pragma once

#include <cstddef>

namespace rmpkit::test {

/// Starts counting every heap allocation of the process, or (this_thread_only) those of the calling thread only:
/// a loop's own allocations while other threads (a file writer, an input reader) may allocate for themselves.
void startCountingAllocations(bool this_thread_only = false);
/// Stops counting and returns how many allocations were made since the start.
std::size_t stopCountingAllocations();

}  // namespace rmpkit::test
