# ctest driver for one firmware image: runs QEMU, shows its output, and passes only if the
# exit status equals EXIT_CODE and (if set) the output matches OUTPUT_REGEX.
# Why a script and not add_test(COMMAND qemu ...) with PASS_REGULAR_EXPRESSION: that
# property makes ctest ignore the exit status, which is the image's verdict.
# Inputs: QEMU, QEMU_ARGS ('|'-separated), IMAGE, EXIT_CODE, OUTPUT_REGEX, TIMEOUT.
string(REPLACE "|" ";" _args "${QEMU_ARGS}")
execute_process(
  COMMAND ${QEMU} ${_args} -kernel ${IMAGE}
  INPUT_FILE /dev/null
  OUTPUT_VARIABLE _out
  ERROR_VARIABLE _out
  RESULT_VARIABLE _rc
  TIMEOUT ${TIMEOUT})
message("${_out}")
if(NOT "${_rc}" STREQUAL "${EXIT_CODE}")
  message(FATAL_ERROR "image ${IMAGE}: QEMU exit status '${_rc}', expected ${EXIT_CODE}")
endif()
if(OUTPUT_REGEX AND NOT _out MATCHES "${OUTPUT_REGEX}")
  message(FATAL_ERROR "image ${IMAGE}: output does not match '${OUTPUT_REGEX}'")
endif()
message("image ${IMAGE}: exit status ${_rc} as expected")
