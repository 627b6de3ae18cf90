# hqp_bench: cold and warm-started solve times of core/hqp on quadruped-shaped stacks.
add_executable(hqp_bench hqp_bench.cpp)
# test data generators by project path (tests/hqp/...), not by a bare name on the include path
target_include_directories(hqp_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(hqp_bench PRIVATE hqpctl_hqp hqpctl_alloc_counter hqpctl_warnings)
