# can_bench: ns per frame encode/decode and per bus/driver/supervisor operation (host).
add_executable(can_bench can_bench.cpp)
target_link_libraries(can_bench PRIVATE hqpctl_hal hqpctl_alloc_counter hqpctl_warnings)
