#pragma once
// Counts every allocation of a test binary, for the tests that prove a per-step path allocates
// nothing (tests/core/allocation_test.cpp, tests/world/allocation_test.cpp). Linking the target
// gaitgen_test_allocation_counter replaces the global operator new and delete, all their forms,
// with ones that count; a binary links it only when counting is what it tests.

namespace gaitgen::testing {

/// Allocations through operator new (every form) since the program started, plus those counted
/// by CountAllocation.
long AllocationCount();

/// Counts one allocation made elsewhere (Bullet's allocator hook, for example).
void CountAllocation();

}  // namespace gaitgen::testing
