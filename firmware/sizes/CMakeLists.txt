# Flash per solver instantiation (see README.md, "Sizes"): images that differ only in the
# capacities qp::Solver is instantiated with. Each runs under QEMU (it must solve the hand
# problem), and fw_sizes prints the table and checks that one more capacity adds only the
# small per-size wrapper, not another copy of the algorithm.
# label -> compile definitions (',' separated)
set(_labels baseline 8x16 32x64 64x128 8x16+64x128)
set(_defs_baseline "SIZE_BASELINE")
set(_defs_8x16 "SIZE_A_N=8,SIZE_A_M=16")
set(_defs_32x64 "SIZE_A_N=32,SIZE_A_M=64")
set(_defs_64x128 "SIZE_A_N=64,SIZE_A_M=128")
set(_defs_8x16+64x128 "SIZE_A_N=8,SIZE_A_M=16,SIZE_B_N=64,SIZE_B_M=128")
set(_report_args "")
foreach(_label IN LISTS _labels)
  string(REPLACE "," ";" _defs "${_defs_${_label}}")
  string(MAKE_C_IDENTIFIER "fw_size_${_label}" _name)
  hqpctl_add_firmware_image(NAME ${_name} SOURCES size_image.cpp LIBS hqpctl_qp
    DEFINITIONS HQPCTL_SCALAR=${HQPCTL_SCALAR} ${_defs} TIMEOUT 30)
  list(APPEND _report_args "${_label}=$<TARGET_FILE:${_name}>")
endforeach()
list(JOIN _report_args "|" _report)
set(_extra_rows "smoke=$<TARGET_FILE:fw_smoke>")
if(TARGET fw_control)  # the whole control step (firmware/control_task); its stack: fw_control_replay_stand
  string(APPEND _extra_rows "|fw_control=$<TARGET_FILE:fw_control>")
endif()
add_test(NAME fw_sizes
  COMMAND ${CMAKE_COMMAND} -DSIZE=${HQPCTL_ARM_SIZE} "-DIMAGES=${_report}"
    -DSCALAR=${HQPCTL_SCALAR} -DCORE=${HQPCTL_TARGET_CORE}
    "-DEXTRA=${_extra_rows}" -P ${CMAKE_CURRENT_SOURCE_DIR}/sizes_report.cmake)
set_tests_properties(fw_sizes PROPERTIES LABELS sizes TIMEOUT 60)
