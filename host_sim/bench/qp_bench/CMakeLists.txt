# qp_bench: cold and warm-started solve times of core/qp on a reproducible random family.
add_executable(qp_bench qp_bench.cpp)
target_include_directories(qp_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/qp)
target_link_libraries(qp_bench PRIVATE hqpctl_qp hqpctl_alloc_counter hqpctl_warnings)
