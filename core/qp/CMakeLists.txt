# core/qp: dense, allocation-free active-set QP solver (Goldfarb-Idnani dual active set with
# proximal-point iterations for semidefinite P). One compiled algorithm per scalar.
add_library(hqpctl_qp STATIC status.cpp solver_core.cpp)
target_include_directories(hqpctl_qp PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hqpctl_qp PUBLIC hqpctl_linalg hqpctl_target_rules)
