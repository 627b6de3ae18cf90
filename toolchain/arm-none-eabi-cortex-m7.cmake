# Cortex-M7 with a double-precision FPU (e.g. STM32H7, QEMU mps2-an500): double builds.
set(HQPCTL_CPU_FLAGS "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard")
set(HQPCTL_TARGET_CORE "cortex-m7" CACHE STRING "")
set(HQPCTL_QEMU_MACHINE "mps2-an500" CACHE STRING "QEMU machine that runs the images")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake)
