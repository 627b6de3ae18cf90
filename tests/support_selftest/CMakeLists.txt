hqpctl_add_test(NAME test_support SOURCES test_alloc_counter.cpp)
