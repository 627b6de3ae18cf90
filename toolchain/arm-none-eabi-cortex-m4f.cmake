# Cortex-M4F with a single-precision FPU (e.g. STM32F4, QEMU mps2-an386): float builds only,
# because double is software floating point there (~22x the instructions).
set(HQPCTL_CPU_FLAGS "-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(HQPCTL_TARGET_CORE "cortex-m4f" CACHE STRING "")
set(HQPCTL_QEMU_MACHINE "mps2-an386" CACHE STRING "QEMU machine that runs the images")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake)
