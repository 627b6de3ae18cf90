# hal/odrive: ODrive CAN Simple protocol and joint driver. Target side: no heap.
add_library(hqpctl_hal_odrive STATIC odrive_protocol.cpp odrive_joint_driver.cpp)
target_include_directories(hqpctl_hal_odrive PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hqpctl_hal_odrive PUBLIC hqpctl_hal_can hqpctl_hal_joint hqpctl_target_rules)
