// Counts calls of the global operator new. Linking tests/common/alloc_counter.cpp replaces operator new for the
// whole binary, so allocation tests live in binaries of their own.
#pragma once

namespace ipbench::test {

/// Starts counting allocations from zero.
void start_counting_allocations();
/// Stops counting and returns the number of operator new / new[] calls since start_counting_allocations().
long stop_counting_allocations();

}  // namespace ipbench::test
