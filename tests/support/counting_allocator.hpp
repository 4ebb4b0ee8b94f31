#pragma once
// Counts heap allocations: counting_allocator.cpp replaces the global operator new (so a test
// binary links it at most once, and is a binary of its own). Under AddressSanitizer, which owns
// operator new itself, the replacement is left out and counting_allocations() is false.

namespace frogger::test {

/// Whether this build counts (false under AddressSanitizer).
bool counting_allocations();

/// Allocations through operator new since the program started.
long allocation_count();

}  // namespace frogger::test
