# firmware/control_loop: the control step shared by the host simulation and the target images.
# Target side: no heap, no host headers.
add_library(hqpctl_control_loop STATIC control_loop.cpp)
target_include_directories(hqpctl_control_loop PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hqpctl_control_loop PUBLIC hqpctl_hal_can hqpctl_hal_joint hqpctl_hal_supervision hqpctl_target_rules)
