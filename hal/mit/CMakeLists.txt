# hal/mit: MIT-mode (Mini Cheetah / CubeMars) codec and joint driver. Target side: no heap.
add_library(hqpctl_hal_mit STATIC mit_limits.cpp mit_codec.cpp mit_joint_driver.cpp)
target_include_directories(hqpctl_hal_mit PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hqpctl_hal_mit PUBLIC hqpctl_hal_can hqpctl_hal_joint hqpctl_target_rules)
