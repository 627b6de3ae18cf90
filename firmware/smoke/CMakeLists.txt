# Placeholder until core/qp compiles: exercises the console and instruction counter.
hqpctl_add_firmware_image(NAME fw_smoke SOURCES smoke_main.cpp
  DEFINITIONS HQPCTL_SCALAR=${HQPCTL_SCALAR} COUNT_INSTRUCTIONS TIMEOUT 60)
