// The allocation counter must see real allocations, or every "zero allocations" test is hollow.
#include <CppUTest/TestHarness.h>

#include <memory>

#include "alloc_counter.h"

TEST_GROUP(AllocationCounter){};

TEST(AllocationCounter, CountsOperatorNew) {
  CHECK_TRUE(hqpctl::test::heap_counting_active());
  hqpctl::test::AllocationCounter counter;
  auto p = std::make_unique<int[]>(64);
  p[0] = 1;
  CHECK_TRUE(counter.allocations() >= 1);
}

TEST(AllocationCounter, ZeroWhenNothingAllocates) {
  hqpctl::test::AllocationCounter counter;
  volatile int x = 0;
  for (int i = 0; i < 100; ++i) x = x + i;
  LONGS_EQUAL(0, counter.allocations());
}
