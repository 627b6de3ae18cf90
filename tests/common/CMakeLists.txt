# Tests of core/common: HQPCTL_ASSERT catches out-of-range indices and capacities in core/ and
# hal/ when the checks are on (Debug, or -DHQPCTL_ASSERTS=ON), and costs nothing when off.
hqpctl_add_test(NAME test_assert SOURCES test_assert.cpp
  LIBS hqpctl_hqp hqpctl_model hqpctl_hal_supervision TIMEOUT 30)
