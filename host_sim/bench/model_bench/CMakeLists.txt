# model_bench: µs per control-step model evaluation (FK + M + h + contact Jacobians + J̇v).
add_executable(model_bench model_bench.cpp)
target_link_libraries(model_bench PRIVATE hqpctl_model hqpctl_alloc_counter hqpctl_warnings)
