# core/mpc: linear, time-varying and hierarchical MPC over core/qp and core/hqp. One compiled
# algorithm per scalar (float, double); capacities are template parameters of the owners.
add_library(hqpctl_mpc STATIC status.cpp condensed_core.cpp discretize.cpp nonlinear_core.cpp
  unicycle_fleet.cpp riccati_ipm.cpp)
target_include_directories(hqpctl_mpc PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hqpctl_mpc PUBLIC hqpctl_qp hqpctl_hqp hqpctl_linalg hqpctl_target_rules)
