# Prints text/data/bss (arm-none-eabi-size) of the size-probe images as a Markdown table,
# with the text each variant adds over the baseline, and checks the design rule of core/qp:
# the algorithm is compiled once per scalar, so a second capacity in the same image may add
# only the per-size wrapper (qp::Solver<T, N, M>: constructor + workspace set-up).
# Inputs: SIZE, IMAGES ('|'-separated label=path, first is the baseline), SCALAR, CORE,
#         EXTRA (optional label=path rows printed without the check).
# Limit: a second instantiation adds at most kMaxPerSizeBytes of text. A second copy of
# the algorithm would add its full size (several KiB; see the table).
set(kMaxPerSizeBytes 1024)

function(read_size path out_text out_data out_bss)
  execute_process(COMMAND ${SIZE} -B "${path}" OUTPUT_VARIABLE _out RESULT_VARIABLE _rc)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "${SIZE} failed on ${path}")
  endif()
  string(REGEX MATCH "\n *([0-9]+)[ \t]+([0-9]+)[ \t]+([0-9]+)" _m "${_out}")
  set(${out_text} ${CMAKE_MATCH_1} PARENT_SCOPE)
  set(${out_data} ${CMAKE_MATCH_2} PARENT_SCOPE)
  set(${out_bss} ${CMAKE_MATCH_3} PARENT_SCOPE)
endfunction()

string(REPLACE "|" ";" _images "${IMAGES}")
set(_table "| image (${CORE}, ${SCALAR}) | text | data | bss | text over baseline |\n|---|---:|---:|---:|---:|\n")
set(_base "")
foreach(_entry IN LISTS _images)
  string(REGEX MATCH "^([^=]+)=(.*)$" _m "${_entry}")
  set(_label ${CMAKE_MATCH_1})
  set(_path ${CMAKE_MATCH_2})
  read_size("${_path}" _text _data _bss)
  if(_base STREQUAL "")
    set(_base ${_text})
  endif()
  math(EXPR _delta "${_text} - ${_base}")
  set(_text_of_${_label} ${_text})
  string(APPEND _table "| ${_label} | ${_text} | ${_data} | ${_bss} | ${_delta} |\n")
endforeach()
if(EXTRA)
  string(REPLACE "|" ";" _extra "${EXTRA}")
  foreach(_entry IN LISTS _extra)
    string(REGEX MATCH "^([^=]+)=(.*)$" _m "${_entry}")
    read_size("${CMAKE_MATCH_2}" _text _data _bss)
    math(EXPR _delta "${_text} - ${_base}")
    string(APPEND _table "| ${CMAKE_MATCH_1} | ${_text} | ${_data} | ${_bss} | ${_delta} |\n")
  endforeach()
endif()
message("${_table}")

# One capacity vs another (the algorithm copy is shared; only constants in the wrapper
# differ) and one vs two capacities in the same image.
math(EXPR _solver "${_text_of_8x16} - ${_text_of_baseline}")
math(EXPR _second "${_text_of_8x16+64x128} - ${_text_of_64x128}")
math(EXPR _spread "${_text_of_64x128} - ${_text_of_8x16}")
message("solver code (8x16 over baseline): ${_solver} bytes")
message("a second capacity in the same image (8x16+64x128 over 64x128): ${_second} bytes")
message("64x128 over 8x16: ${_spread} bytes")
if(_second GREATER kMaxPerSizeBytes)
  message(FATAL_ERROR "a second solver capacity costs ${_second} bytes of text "
    "(limit ${kMaxPerSizeBytes}): the algorithm seems to be compiled once per size")
endif()
