# hal/supervision: reply deadlines, drive faults, bus-off, implausible feedback -> damping -> disable. Target side.
add_library(hqpctl_hal_supervision STATIC feedback_check.cpp supervisor.cpp)
target_include_directories(hqpctl_hal_supervision PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hqpctl_hal_supervision PUBLIC hqpctl_hal_joint hqpctl_target_rules)
