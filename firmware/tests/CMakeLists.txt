# Cross-build checks of the target runtime itself (run under QEMU by ctest, label qemu):
# each proves that a failure path really ends the emulator with its documented exit code.
hqpctl_add_firmware_image(NAME fw_fault_exits_1 SOURCES fault_image.cpp
  EXIT_CODE 1 OUTPUT_REGEX "FAULT: HardFault" TIMEOUT 30)
hqpctl_add_firmware_image(NAME fw_stack_overflow_exits_1 SOURCES stack_overflow_image.cpp
  EXIT_CODE 1 OUTPUT_REGEX "FAULT: HardFault .*cfsr=0x000000(82|10|90|92)" TIMEOUT 30)
hqpctl_add_firmware_image(NAME fw_heap_trap_exits_3 SOURCES heap_trap_image.cpp
  EXIT_CODE 3 OUTPUT_REGEX "HEAP USED: malloc" TIMEOUT 30)
hqpctl_add_firmware_image(NAME fw_new_trap_exits_3 SOURCES new_trap_image.cpp
  EXIT_CODE 3 OUTPUT_REGEX "HEAP USED: " TIMEOUT 30)
hqpctl_add_firmware_image(NAME fw_exit_code_passes_through SOURCES exit_code_image.cpp
  EXIT_CODE 42 OUTPUT_REGEX "exit with 42" TIMEOUT 30)
hqpctl_add_firmware_image(NAME fw_instruction_counter SOURCES instruction_counter_image.cpp
  COUNT_INSTRUCTIONS OUTPUT_REGEX "monotonic over 50000 reads: ok" TIMEOUT 60)
