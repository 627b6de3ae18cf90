# wbc_bench: time of the full whole-body-control step (core/model quantities + task assembly +
# HQP) on realistic moving states. The plant is "ideal": it integrates the controller's own
# accelerations, so no MuJoCo is needed and every step is a warm, slowly changing problem.
add_executable(wbc_bench wbc_bench.cpp passivity_bench.cpp id_hqp_bench.cpp)
target_link_libraries(wbc_bench PRIVATE hqpctl_wbc hqpctl_wbc_passivity hqpctl_wbc_id_hqp hqpctl_alloc_counter hqpctl_warnings)
