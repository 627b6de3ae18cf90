# Test support shared by every layer's tests: allocation counting, CPU time, one main.
add_library(hqpctl_test_support STATIC alloc_counter.cpp test_main.cpp)
target_include_directories(hqpctl_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hqpctl_test_support PUBLIC CppUTest CppUTestExt)
# malloc interposition needs the -fno-builtin spelling of these names in this file only.
set_source_files_properties(alloc_counter.cpp PROPERTIES COMPILE_OPTIONS "-fno-builtin")
