# Test support shared by every layer's tests and the benchmarks: allocation counting, one main.
# The allocation counter is its own library so benchmarks (host_sim/bench) can report
# "heap allocations per solve" with the same mechanism the tests use.
add_library(hqpctl_alloc_counter STATIC alloc_counter.cpp)
target_include_directories(hqpctl_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# malloc interposition: the compiler must not treat these names as builtins in this file.
set_source_files_properties(alloc_counter.cpp PROPERTIES COMPILE_OPTIONS "-fno-builtin")

add_library(hqpctl_test_support STATIC test_main.cpp)
target_include_directories(hqpctl_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hqpctl_test_support PUBLIC hqpctl_alloc_counter CppUTest CppUTestExt)
# doc_figure.h reads the design notes' figures from the source tree.
target_compile_definitions(hqpctl_test_support PUBLIC HQPCTL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
