#pragma once
// Counts heap allocations made through operator new while a ScopedAllocationCount lives, so
// tests can prove that a hot path does not allocate. The replacement operators live in
// allocation_counter_test.cpp (one definition for the whole unit_tests binary).
#include <atomic>
#include <cstddef>

namespace pickplace::test {

std::atomic<long>& allocationCount();
std::atomic<bool>& countingAllocations();

class ScopedAllocationCount {
 public:
  ScopedAllocationCount() {
    allocationCount() = 0;
    countingAllocations() = true;
  }
  ~ScopedAllocationCount() { countingAllocations() = false; }
  long count() const { return allocationCount().load(); }
};

}  // namespace pickplace::test
