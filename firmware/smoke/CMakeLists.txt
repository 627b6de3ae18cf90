# Firmware smoke image: the core/qp solver on the target, under QEMU (see README.md).
set(_mm_dir ${PROJECT_SOURCE_DIR}/tests/data/maros_meszaros)
# Every Maros-Meszaros problem that fits a 32 x 64 solver (n <= 32, m <= 64).
set(_mm_names GENHS28 HS118 HS21 HS268 HS35 HS35MOD HS51 HS52 HS53 HS76 LOTSCHD QAFIRO
  QPTEST S268 TAME ZECEVIC2)
set(_mm_files "")
foreach(_name IN LISTS _mm_names)
  list(APPEND _mm_files ${_mm_dir}/${_name}.json)
endforeach()
set(_generated ${CMAKE_CURRENT_BINARY_DIR}/generated/firmware/smoke/maros_meszaros_problems.h)
string(REPLACE ";" "|" _mm_files_arg "${_mm_files}")
add_custom_command(OUTPUT ${_generated}
  COMMAND ${CMAKE_COMMAND} -DOUT=${_generated} "-DFILES=${_mm_files_arg}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_problems.cmake
  DEPENDS ${_mm_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_problems.cmake
  COMMENT "Embedding ${_mm_names} in the smoke image"
  VERBATIM)

hqpctl_add_firmware_image(NAME fw_smoke SOURCES smoke_main.cpp ${_generated}
  LIBS hqpctl_qp DEFINITIONS HQPCTL_SCALAR=${HQPCTL_SCALAR}
  COUNT_INSTRUCTIONS OUTPUT_REGEX "Maros-Meszaros: [0-9]+ of [0-9]+ correct" TIMEOUT 120)
target_include_directories(fw_smoke PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# core/hqp on the target: instructions per solve of the quadruped-shaped stack, cold and on the
# warm paths (see README.md, "HQP warm paths"); ~1 s under QEMU.
hqpctl_add_firmware_image(NAME fw_hqp_warm SOURCES hqp_warm_main.cpp
  LIBS hqpctl_hqp DEFINITIONS HQPCTL_SCALAR=${HQPCTL_SCALAR}
  COUNT_INSTRUCTIONS OUTPUT_REGEX "hqp warm: all solves accepted" TIMEOUT 60)
