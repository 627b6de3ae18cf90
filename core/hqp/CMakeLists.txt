# core/hqp: the priority cascade (strict priorities, slacks, null-space bases from a
# rank-revealing LQ) over core/qp. One compiled algorithm per scalar (float, double).
add_library(hqpctl_hqp STATIC status.cpp rank_revealing_lq.cpp hqp_core.cpp)
target_include_directories(hqpctl_hqp PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hqpctl_hqp PUBLIC hqpctl_qp hqpctl_linalg hqpctl_target_rules)
if(NOT HQPCTL_HOST)
  # Cortex-M: the LQ's kernels at -O3 (the target's Release is -O2). GCC then unrolls the
  # fixed-size block loops of the compact-WY update (B = 4 reflectors), so the accumulators
  # stay in registers instead of a load and a store per multiply-add: a whole-body-controller
  # step on the Cortex-M7 went from 1.04 M to 0.71 M instructions (fw_control replay, stand),
  # the same results to the bit. Host builds are -O3 already.
  set_source_files_properties(rank_revealing_lq.cpp PROPERTIES COMPILE_OPTIONS "-O3")
endif()
