// Counts heap allocations: every global operator new (plain, array, nothrow, aligned) and the C allocation
// functions malloc, calloc, realloc, aligned_alloc, posix_memalign, memalign, valloc, pvalloc (Eigen allocates with
// malloc, so counting operator new alone misses its heap temporaries). Linking tests/common/alloc_counter.cpp
// replaces those functions for the whole binary (under ASan it installs ASan's allocation hook instead), so
// allocation tests live in binaries of their own.
#pragma once

namespace ipbench::test {

/// Starts counting allocations from zero.
void start_counting_allocations();
/// Stops counting and returns the number of allocations (operator new or C allocation calls) since the start.
long stop_counting_allocations();

}  // namespace ipbench::test
