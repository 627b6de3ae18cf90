# firmware/control_loop: the control step shared by the host simulation and the target images.
# Target side: no heap, no host headers.
add_library(hqpctl_control_loop STATIC control_loop.cpp)
target_include_directories(hqpctl_control_loop PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hqpctl_control_loop PUBLIC hqpctl_hal_can hqpctl_hal_joint hqpctl_hal_supervision hqpctl_target_rules)

# The whole-body controller behind the Controller interface (needs core/wbc and core/model).
if(TARGET hqpctl_wbc AND TARGET hqpctl_model AND TARGET hqpctl_estimation)
  add_library(hqpctl_control_loop_wbc STATIC wbc_stand_controller.cpp)
  target_include_directories(hqpctl_control_loop_wbc PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(hqpctl_control_loop_wbc PUBLIC hqpctl_control_loop hqpctl_wbc hqpctl_model hqpctl_estimation
                        hqpctl_target_rules)
endif()
