# hal/can: frame, bus interface, loopback bus, MCU ring-buffer bus, SLCAN serial framing.
# Target side: no heap.
add_library(hqpctl_hal_can STATIC loopback_bus.cpp mcu_can_bus.cpp slcan.cpp)
target_include_directories(hqpctl_hal_can PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hqpctl_hal_can PUBLIC hqpctl_target_rules)
