#pragma once
/// Counts heap allocations made through the global operator new / malloc-free paths of C++.
/// Linking tests/support/allocation_counter.cpp replaces the global allocation functions.
///
///   semiactive::testing::AllocationCounter counter;   // starts counting
///   controller.step(...);
///   EXPECT_EQ(counter.allocations(), 0);
#include <cstddef>

namespace semiactive::testing {

/// Number of calls to the global operator new (all forms) since the program started.
std::size_t total_allocations() noexcept;

/// Counts the allocations made between its construction and each call to allocations().
class AllocationCounter {
 public:
  AllocationCounter() noexcept : start_(total_allocations()) {}
  std::size_t allocations() const noexcept { return total_allocations() - start_; }

 private:
  std::size_t start_;
};

}  // namespace semiactive::testing
