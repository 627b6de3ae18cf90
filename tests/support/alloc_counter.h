#pragma once
// Counts heap allocations in the whole test process, so a test can *prove* that a control step
// allocates nothing: every malloc/calloc/realloc/aligned allocation (and so every operator new,
// which goes through malloc in libstdc++) increments one counter.
//
//   hqpctl::test::AllocationCounter counter;   // snapshot
//   solver.solve(...);
//   LONGS_EQUAL(0, counter.allocations());      // allocations since the snapshot
//
// Normal builds interpose malloc & co. in the test executable; sanitizer builds use the
// sanitizer's malloc hooks instead (the sanitizer owns malloc there).
#include <cstdint>

namespace hqpctl::test {

/// Total number of heap allocations made by this process so far.
std::int64_t heap_allocations_total();

/// True when allocations are really counted in this build (the test should fail otherwise).
bool heap_counting_active();

class AllocationCounter {
 public:
  AllocationCounter() : start_(heap_allocations_total()) {}
  std::int64_t allocations() const { return heap_allocations_total() - start_; }
  void reset() { start_ = heap_allocations_total(); }

 private:
  std::int64_t start_;
};

}  // namespace hqpctl::test
