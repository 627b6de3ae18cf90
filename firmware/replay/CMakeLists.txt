# firmware/replay: the recording of a control run (replay_format.h: hqp_sim writes it, the
# fw_control image replays it) and the comparison of sent frames with it. Host and target.
add_library(hqpctl_replay STATIC frame_compare.cpp)
target_include_directories(hqpctl_replay PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hqpctl_replay PUBLIC hqpctl_hal_can hqpctl_hal_mit hqpctl_target_rules)
