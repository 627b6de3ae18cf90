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
# hal on the target: its codecs, supervisor and MCU ring-buffer bus in the target's arithmetic,
# and instructions per frame operation (hal/README.md's table). It lives here, not in hal/,
# because it needs firmware/target's runtime (console, instruction counter) and hal stands alone.
hqpctl_add_firmware_image(NAME hal_target_check SOURCES hal_target_check.cpp
  LIBS hqpctl_hal COUNT_INSTRUCTIONS OUTPUT_REGEX "hal target checks: all passed")

# No heap, no exceptions, no RTTI, proved by symbol tables (see check_symbols.cmake):
#  - every static library of the cross build from core/, hal/ and firmware/ references none
#    of the allocator / exception / RTTI symbols (nm -u), one test per library;
#  - the linked smoke image contains none of them at all (nm), libc and libstdc++ included;
#  - negative control: the operator-new trap image must show operator new, or the check
#    would be blind.
set(_check ${CMAKE_CURRENT_SOURCE_DIR}/check_symbols.cmake)
function(_hqpctl_collect_static_libraries dir out)
  get_property(_targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  set(_libs "")
  foreach(_t IN LISTS _targets)
    get_target_property(_type ${_t} TYPE)
    if(_type STREQUAL "STATIC_LIBRARY")
      list(APPEND _libs ${_t})
    endif()
  endforeach()
  get_property(_subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(_sub IN LISTS _subdirs)
    _hqpctl_collect_static_libraries(${_sub} _sub_libs)
    list(APPEND _libs ${_sub_libs})
  endforeach()
  set(${out} ${_libs} PARENT_SCOPE)
endfunction()
set(_libraries "")
foreach(_layer core hal firmware)
  _hqpctl_collect_static_libraries(${PROJECT_SOURCE_DIR}/${_layer} _layer_libs)
  list(APPEND _libraries ${_layer_libs})
endforeach()
foreach(_lib IN LISTS _libraries)
  add_test(NAME fw_no_heap_symbols_${_lib}
    COMMAND ${CMAKE_COMMAND} -DNM=${HQPCTL_ARM_NM} -DFILES=$<TARGET_FILE:${_lib}> -DMODE=undefined
      -P ${_check})
  set_tests_properties(fw_no_heap_symbols_${_lib} PROPERTIES LABELS symbols TIMEOUT 60)
endforeach()
# The runtime's own objects (an OBJECT library: checked through its object files).
add_test(NAME fw_no_heap_symbols_runtime
  COMMAND ${CMAKE_COMMAND} -DNM=${HQPCTL_ARM_NM} "-DFILES=$<JOIN:$<TARGET_OBJECTS:hqpctl_firmware_target>,|>"
    -DMODE=undefined -P ${_check})
add_test(NAME fw_no_heap_symbols_smoke_image
  COMMAND ${CMAKE_COMMAND} -DNM=${HQPCTL_ARM_NM} -DFILES=$<TARGET_FILE:fw_smoke> -DMODE=all
    -P ${_check})
add_test(NAME fw_no_heap_symbols_check_can_fail
  COMMAND ${CMAKE_COMMAND} -DNM=${HQPCTL_ARM_NM} -DFILES=$<TARGET_FILE:fw_new_trap_exits_3>
    -DMODE=all -DEXPECT=present -P ${_check})
set_tests_properties(fw_no_heap_symbols_runtime fw_no_heap_symbols_smoke_image
  fw_no_heap_symbols_check_can_fail PROPERTIES LABELS symbols TIMEOUT 60)
