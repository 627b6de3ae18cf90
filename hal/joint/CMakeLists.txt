# hal/joint: protocol-independent joint-drive interface (header only).
add_library(hqpctl_hal_joint INTERFACE)
target_include_directories(hqpctl_hal_joint INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(hqpctl_hal_joint INTERFACE hqpctl_hal_can)
