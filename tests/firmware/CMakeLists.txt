# Host-side tests of firmware code that does not need the target: the console's number
# formatting (firmware/target/console.cpp) with a fake semihost_write.
hqpctl_add_test(NAME test_firmware_console
  SOURCES test_console.cpp fake_semihosting.cpp ${PROJECT_SOURCE_DIR}/firmware/target/console.cpp
  LIBS hqpctl_target_rules)
target_include_directories(test_firmware_console PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})

# firmware/replay: the recording's byte layout and the comparison of sent frames (the verdict
# of the fw_control replay tests under QEMU).
hqpctl_add_test(NAME test_firmware_replay SOURCES test_replay.cpp LIBS hqpctl_replay)
