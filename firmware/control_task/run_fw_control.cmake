# ctest driver for one run of the fw_control image (firmware/control_task/CMakeLists.txt).
# Runs QEMU with the image's options, shows its output, passes only if QEMU's exit status
# (the image's verdict, image/exit_codes.h) is EXIT_CODE; then, if PROFILE is set, prints the
# instructions per phase over the steps in which the controller ran (median and max, from the
# per-step lines the image wrote, step_stats.h), and, if SIZE is set, the image's text, data,
# bss and the stack high-water mark the run printed.
# Inputs: QEMU, QEMU_ARGS ('|'-separated), IMAGE, OPTIONS ('|'-separated key=value for
#         -append), EXIT_CODE, TIMEOUT, [PROFILE], [SIZE], [LABEL].
string(REPLACE "|" ";" _args "${QEMU_ARGS}")
string(REPLACE "|" " " _options "${OPTIONS}")
if(PROFILE)
  file(REMOVE "${PROFILE}")
  string(APPEND _options " profile=${PROFILE}")
endif()
execute_process(
  COMMAND ${QEMU} ${_args} -kernel ${IMAGE} -append "${_options}"
  INPUT_FILE /dev/null
  OUTPUT_VARIABLE _out
  ERROR_VARIABLE _out
  RESULT_VARIABLE _rc
  TIMEOUT ${TIMEOUT})
message("${_out}")
if(NOT "${_rc}" STREQUAL "${EXIT_CODE}")
  message(FATAL_ERROR "${LABEL}: QEMU exit status '${_rc}', expected ${EXIT_CODE} "
    "(image/exit_codes.h: 19 mismatch, 20 overrun, 21 over budget, 24 overrun path not as documented)")
endif()

# Median and max of each column of the profile's controller steps.
if(PROFILE)
  file(STRINGS "${PROFILE}" _lines)
  list(POP_FRONT _lines _header)  # step total decode model assembly solve supervision encode late controller
  set(_names total decode model assembly solve supervision encode)
  foreach(_name IN LISTS _names)
    set(_col_${_name} "")
  endforeach()
  set(_n 0)
  foreach(_line IN LISTS _lines)
    string(REPLACE " " ";" _f "${_line}")
    list(GET _f 9 _controller)
    if(NOT _controller EQUAL 1)
      continue()
    endif()
    math(EXPR _n "${_n} + 1")
    set(_i 1)
    foreach(_name IN LISTS _names)
      list(GET _f ${_i} _v)
      list(APPEND _col_${_name} ${_v})
      math(EXPR _i "${_i} + 1")
    endforeach()
  endforeach()
  if(_n EQUAL 0)
    message(FATAL_ERROR "${LABEL}: no controller step in ${PROFILE}")
  endif()
  math(EXPR _mid "${_n} / 2")
  set(_head "| ${LABEL} (${_n} controller steps) |")
  set(_rule "|---|")
  set(_med "| median |")
  set(_max "| max |")
  foreach(_name IN LISTS _names)
    list(SORT _col_${_name} COMPARE NATURAL)
    list(GET _col_${_name} ${_mid} _m)
    list(GET _col_${_name} -1 _x)
    string(APPEND _head " ${_name} |")
    string(APPEND _rule "---:|")
    string(APPEND _med " ${_m} |")
    string(APPEND _max " ${_x} |")
  endforeach()
  message("instructions per step:\n${_head}\n${_rule}\n${_med}\n${_max}")
endif()

if(SIZE)
  # -A: the sections; text = .text + .ARM.exidx + .init_array (what the code flash holds
  # besides .data's initial values), bss without .stack (the reserved stack and fault stack).
  execute_process(COMMAND ${SIZE} -A "${IMAGE}" OUTPUT_VARIABLE _sz RESULT_VARIABLE _src)
  foreach(_sec text ARM.exidx init_array data bss stack)
    string(REPLACE "." "\\." _re "${_sec}")
    string(REGEX MATCH "\n\\.${_re} +([0-9]+)" _m "${_sz}")
    set(_s_${_sec} 0)
    if(CMAKE_MATCH_1)
      set(_s_${_sec} ${CMAKE_MATCH_1})
    endif()
  endforeach()
  math(EXPR _text "${_s_text} + ${_s_ARM.exidx} + ${_s_init_array}")
  string(REGEX MATCH "stack high-water mark ([0-9]+) of ([0-9]+) bytes" _m "${_out}")
  set(_stack ${CMAKE_MATCH_1})
  set(_stack_size ${CMAKE_MATCH_2})
  if(NOT _stack)
    message(FATAL_ERROR "${LABEL}: the run printed no stack high-water mark")
  endif()
  math(EXPR _ram "${_s_data} + ${_s_bss} + ${_stack}")
  message("sizes of ${LABEL}, bytes:\n| text | data | bss | stack high-water (of ${_stack_size}) | "
    "data + bss + stack high-water |\n|---:|---:|---:|---:|---:|\n"
    "| ${_text} | ${_s_data} | ${_s_bss} | ${_stack} | ${_ram} |")
  # The stack is sized from the high-water mark: keep half of it spare.
  math(EXPR _half "${_stack_size} / 2")
  if(_stack GREATER _half)
    message(FATAL_ERROR "${LABEL}: stack high-water mark ${_stack} of ${_stack_size} bytes: "
      "less than half spare (raise HQPCTL_FW_CONTROL_STACK)")
  endif()
endif()
message("${LABEL}: exit status ${_rc} as expected")
