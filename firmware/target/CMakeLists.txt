# Target runtime for the MPS2 boards under QEMU (cross builds only): vector table, reset
# sequence, fault exit, heap trap, semihosting console, SysTick instruction counter, and
# hqpctl_add_firmware_image() that links an image and registers it with ctest.
add_library(hqpctl_firmware_target OBJECT
  console.cpp
  fault.cpp
  heap_trap.cpp
  instruction_counter.cpp
  semihosting.cpp
  stack_guard.cpp
  stack_usage.cpp
  startup.cpp)
target_link_libraries(hqpctl_firmware_target PUBLIC hqpctl_target_rules)
target_include_directories(hqpctl_firmware_target PUBLIC ${PROJECT_SOURCE_DIR})
# The heap trap defines the names the compiler knows as builtins.
set_source_files_properties(heap_trap.cpp PROPERTIES COMPILE_OPTIONS "-fno-builtin")

set(HQPCTL_FIRMWARE_LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld CACHE INTERNAL "")
set(HQPCTL_FIRMWARE_RUN_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/run_image.cmake CACHE INTERNAL "")
find_program(HQPCTL_QEMU qemu-system-arm)
find_program(HQPCTL_ARM_SIZE arm-none-eabi-size)
find_program(HQPCTL_ARM_NM arm-none-eabi-nm)

# Every allocator entry point the heap trap (heap_trap.cpp) replaces.
set(HQPCTL_FIRMWARE_HEAP_WRAPS
  malloc calloc realloc free _malloc_r _calloc_r _realloc_r _free_r CACHE INTERNAL "")

# hqpctl_add_firmware_image(NAME <image> SOURCES <...> [LIBS <...>] [DEFINITIONS <...>]
#                           [EXIT_CODE <n>] [OUTPUT_REGEX <re>] [COUNT_INSTRUCTIONS]
#                           [TIMEOUT <s>] [NO_TEST])
# Links <image>.elf with the target runtime, prints its sizes after linking, and adds the
# ctest test <image> (label qemu) that boots it in QEMU and passes only if QEMU's exit
# status is EXIT_CODE (default 0) and, if given, the output matches OUTPUT_REGEX.
# COUNT_INSTRUCTIONS runs QEMU with -icount shift=0 (1 instruction = 1 ns: deterministic
# SysTick instruction counts, see target/instruction_counter.h).
function(hqpctl_add_firmware_image)
  cmake_parse_arguments(I "COUNT_INSTRUCTIONS;NO_TEST" "NAME;EXIT_CODE;OUTPUT_REGEX;TIMEOUT"
    "SOURCES;LIBS;DEFINITIONS" ${ARGN})
  if(NOT DEFINED I_EXIT_CODE)
    set(I_EXIT_CODE 0)
  endif()
  if(NOT I_TIMEOUT)
    set(I_TIMEOUT 60)
  endif()
  add_executable(${I_NAME} ${I_SOURCES})
  set_target_properties(${I_NAME} PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${HQPCTL_FIRMWARE_LINKER_SCRIPT})
  target_link_libraries(${I_NAME} PRIVATE hqpctl_firmware_target hqpctl_target_rules ${I_LIBS})
  target_compile_definitions(${I_NAME} PRIVATE ${I_DEFINITIONS})
  set(_wraps "")
  foreach(_symbol IN LISTS HQPCTL_FIRMWARE_HEAP_WRAPS)
    list(APPEND _wraps "-Wl,--wrap=${_symbol}")
  endforeach()
  target_link_options(${I_NAME} PRIVATE
    -nostartfiles -T${HQPCTL_FIRMWARE_LINKER_SCRIPT} ${_wraps}
    -Wl,-Map=$<TARGET_FILE_DIR:${I_NAME}>/${I_NAME}.map -Wl,--print-memory-usage)
  add_custom_command(TARGET ${I_NAME} POST_BUILD
    COMMAND ${HQPCTL_ARM_SIZE} $<TARGET_FILE:${I_NAME}>
    VERBATIM)
  if(I_NO_TEST)
    return()
  endif()
  set(_qemu_args -M ${HQPCTL_QEMU_MACHINE} -nographic -semihosting-config enable=on,target=native)
  if(I_COUNT_INSTRUCTIONS)
    list(APPEND _qemu_args -icount shift=0)
  endif()
  string(REPLACE ";" "|" _qemu_args_joined "${_qemu_args}")
  add_test(NAME ${I_NAME}
    COMMAND ${CMAKE_COMMAND} -DQEMU=${HQPCTL_QEMU} "-DQEMU_ARGS=${_qemu_args_joined}"
      -DIMAGE=$<TARGET_FILE:${I_NAME}> -DEXIT_CODE=${I_EXIT_CODE}
      "-DOUTPUT_REGEX=${I_OUTPUT_REGEX}" -DTIMEOUT=${I_TIMEOUT}
      -P ${HQPCTL_FIRMWARE_RUN_SCRIPT})
  set_tests_properties(${I_NAME} PROPERTIES LABELS qemu TIMEOUT ${I_TIMEOUT})
endfunction()
