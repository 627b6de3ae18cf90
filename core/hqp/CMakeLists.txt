# core/hqp: the priority cascade (strict priorities, slacks, null-space bases from a
# rank-revealing LQ) over core/qp. One compiled algorithm per scalar (float, double).
add_library(hqpctl_hqp STATIC status.cpp rank_revealing_lq.cpp hqp_core.cpp)
target_include_directories(hqpctl_hqp PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hqpctl_hqp PUBLIC hqpctl_qp hqpctl_linalg hqpctl_target_rules)
