# Shared part of the bare-metal Arm toolchain files. Included by the per-core files,
# which set HQPCTL_CPU_FLAGS first.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "")
# try_compile cannot link a bare-metal executable without our startup code.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(HQPCTL_TARGET_COMMON_FLAGS
  "-mthumb -ffunction-sections -fdata-sections -fno-common -DEIGEN_NO_MALLOC -DEIGEN_NO_DEBUG")
set(CMAKE_C_FLAGS_INIT "${HQPCTL_CPU_FLAGS} ${HQPCTL_TARGET_COMMON_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT
  "${HQPCTL_CPU_FLAGS} ${HQPCTL_TARGET_COMMON_FLAGS} -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_ASM_FLAGS_INIT "${HQPCTL_CPU_FLAGS} -mthumb")
set(CMAKE_EXE_LINKER_FLAGS_INIT "--specs=nano.specs --specs=rdimon.specs -Wl,--gc-sections")
# Release on the target is -O2, not CMake's -O3: measured on the smoke image (Cortex-M7,
# double, QEMU instruction counts), -O3 executes the same instructions within 0.3% and its
# solver code is 1.2 KiB (9%) larger; -Os is 31% smaller but executes 25% more (firmware/README.md).
# (A cache entry, because CMake appends its own -O3 to *_FLAGS_RELEASE_INIT.)
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Release flags of the target")
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Release flags of the target")

# Headers (Eigen) come from the host's /usr/include/eigen3; libraries only from the sysroot.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
