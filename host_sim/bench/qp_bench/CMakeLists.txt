# qp_bench: cold and warm-started solve times of core/qp on a reproducible random family.
add_executable(qp_bench qp_bench.cpp)
# test data generators by project path (tests/qp/...), not by a bare name on the include path
target_include_directories(qp_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(qp_bench PRIVATE hqpctl_qp hqpctl_alloc_counter hqpctl_warnings)
