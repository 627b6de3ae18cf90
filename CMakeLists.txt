cmake_minimum_required(VERSION 3.21)
project(hqpctl VERSION 0.1.0 LANGUAGES C CXX ASM)

# ---------------------------------------------------------------------------------------------
# hqpctl: hierarchical-QP whole-body control for legged robots, host (Linux) and Cortex-M.
# Host builds: core + hal + host_sim + tests. Cross builds (toolchain/*.cmake): core + the
# target side of hal + firmware images, run under QEMU by ctest.
# ---------------------------------------------------------------------------------------------

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Scalar of the target build: double on the Cortex-M7 (double FPU), float on the Cortex-M4F.
set(HQPCTL_SCALAR "double" CACHE STRING "Scalar type of the firmware build (double or float)")
option(HQPCTL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HQPCTL_FUZZ "Build only the libFuzzer targets of tests/fuzz (clang; preset fuzz)" OFF)
# HQPCTL_ASSERT (core/common/assert.h): programmer-error checks, on in Debug (host-debug), off in
# the other build types unless this option turns them on. One definition for every target, so
# all translation units see the same inline functions.
option(HQPCTL_ASSERTS "HQPCTL_ASSERT checks in every build type (always on in Debug)" OFF)
add_compile_definitions(
  $<IF:$<OR:$<CONFIG:Debug>,$<BOOL:${HQPCTL_ASSERTS}>>,HQPCTL_ASSERT_ENABLED=1,HQPCTL_ASSERT_ENABLED=0>)

if(CMAKE_CROSSCOMPILING)
  set(HQPCTL_HOST OFF)
else()
  set(HQPCTL_HOST ON)
endif()

# Eigen: the Debian package's config on the host; for the cross build the same headers.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

if(HQPCTL_SANITIZE AND HQPCTL_HOST)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings for our own code (third-party headers come in as SYSTEM and stay quiet).
add_library(hqpctl_warnings INTERFACE)
target_compile_options(hqpctl_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Woverloaded-virtual -Wcast-align
  -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough -Wundef
  -Wmissing-declarations -Werror)
if(NOT HQPCTL_HOST)
  target_compile_options(hqpctl_warnings INTERFACE -Wno-psabi)
endif()

# Target-side rules made visible to the compiler: no exceptions, no RTTI on core/hal/firmware
# libraries even in host builds, so a throw or typeid cannot sneak in unnoticed.
add_library(hqpctl_target_rules INTERFACE)
target_compile_options(hqpctl_target_rules INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)
target_compile_definitions(hqpctl_target_rules INTERFACE EIGEN_NO_MALLOC EIGEN_NO_DEBUG)
target_link_libraries(hqpctl_target_rules INTERFACE Eigen3::Eigen hqpctl_warnings)

if(HQPCTL_HOST)
  enable_testing()
  # MuJoCo 2.2.2 (Debian's libmujoco-dev): the plant, the model generator and the oracle of the
  # model tests. Found once, here, and required: a host build without it would silently drop
  # the simulation and every MuJoCo-oracle test. find_path/find_library rather than Debian's
  # CMake config, which fails to generate without the qhull and GL dev packages.
  find_path(HQPCTL_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  find_library(HQPCTL_MUJOCO_LIBRARY mujoco)
  if(NOT HQPCTL_MUJOCO_INCLUDE_DIR OR NOT HQPCTL_MUJOCO_LIBRARY)
    message(FATAL_ERROR "MuJoCo not found (libmujoco-dev): run ./toolchain/setup.sh")
  endif()
  add_library(hqpctl_mujoco INTERFACE IMPORTED GLOBAL)
  target_include_directories(hqpctl_mujoco SYSTEM INTERFACE ${HQPCTL_MUJOCO_INCLUDE_DIR})
  target_link_libraries(hqpctl_mujoco INTERFACE ${HQPCTL_MUJOCO_LIBRARY})
endif()

# The fuzz preset (clang, libFuzzer): tests/fuzz adds the libraries its targets need itself.
if(HQPCTL_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

# Each layer adds the parts that exist: one CMakeLists.txt per concept folder.
add_subdirectory(core)
add_subdirectory(hal)
add_subdirectory(firmware)
if(HQPCTL_HOST)
  add_subdirectory(host_sim)
  add_subdirectory(tests)
elseif(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/firmware/tests)
  enable_testing()
endif()
