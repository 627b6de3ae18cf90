# firmware/control_task: the control loop as firmware runs it, driven by a timer interrupt
# (control_task.h: overrun policy, instructions per phase), the quadruped's target
# configuration (quadruped_config.h), and, in cross builds, the fw_control image (image/):
# the whole control step with the whole-body controller under QEMU. See firmware/README.md.
add_library(hqpctl_control_task STATIC control_task.cpp)
target_include_directories(hqpctl_control_task PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hqpctl_control_task PUBLIC hqpctl_control_loop hqpctl_target_rules)

if(HQPCTL_HOST OR NOT TARGET hqpctl_control_loop_wbc)
  return()
endif()

# The image. Its RAM is the point of the sizes table: the stack is sized from the measured
# high-water mark (fw_control prints it; fw_control_replay_stand checks the margin), not the
# runtime's 64 KiB default.
set(HQPCTL_FW_CONTROL_STACK 16384 CACHE STRING "Stack of the fw_control image, bytes")
hqpctl_add_firmware_image(NAME fw_control
  SOURCES image/fw_control_main.cpp image/system.cpp image/image_args.cpp image/step_stats.cpp
          image/held_link.cpp image/replay_link.cpp image/serial_link.cpp image/pc_sampler.cpp
  LIBS hqpctl_control_task hqpctl_control_loop_wbc hqpctl_replay hqpctl_hal_mit hqpctl_hal_can
  DEFINITIONS HQPCTL_SCALAR=${HQPCTL_SCALAR} HQPCTL_CORE_NAME="${HQPCTL_TARGET_CORE}"
  NO_TEST)
target_link_options(fw_control PRIVATE -Wl,--defsym=__stack_size=${HQPCTL_FW_CONTROL_STACK})

# ---- Tests of the image (label qemu; run_fw_control.cmake is the driver) -------------------
# Replay: hqp_sim (the host build's, HQPCTL_HOST_SIM) records stand, push and three-legs at
# test time (fixtures fw_control_record_<scenario>, ~1 s each; 1.5-2 MB per recording, so not
# checked in); the image replays each and compares its sent frames with the host's, under the
# timer in virtual time (-icount shift=1,sleep=off: 500 M instructions per virtual second;
# sleep=off makes the timer's deadlines exact instruction counts instead of host-time warps
# while the core sleeps, which made ticks come early and steps late at random).
# The verdict (the image's exit status): the frames of every cycle equal to the host's within
# the tolerance (but for at most allow_beyond cycles, each counted and the first one's cycle,
# joint and field printed), the same loop phases and faults in every cycle, zero overruns, the
# largest step within the budget.
#
# Tolerance: q_des, qd_des, kp, kd bit-equal, tau_ff within 1 code (12-bit MIT code: 5.9 mN m
# at the hips' +-12 N m, 8.8 mN m at the knees' +-18 N m). The target's libm and its FMA
# contraction round differently from the host's, which moves tau_ff across a code boundary in
# some cycles. Cycles allowed beyond that (measured, deterministic under -icount): where the
# push and the three-legs transition make the active sets of the HQP levels change, rounding
# can pick another set for a few cycles (M7 push: 3 cycles, at most 53 codes) or, in float,
# for longer (M4F push: 274 cycles, at most 2,092 codes; M4F three-legs: 24, at most 43).
#
# Tick and budget per core: the tick is in instructions (tick_instructions=). The issue's must,
# 480,000 instructions per step on the M7 (1 ms at 480 MHz, one instruction per cycle), is NOT
# met (largest steps: firmware/README.md). The tick is the round period every step of the three
# replays fits in (zero overruns), and each budget is the measured largest step of the scenario
# plus 5 % (the counts are deterministic; the margin catches growth, not noise).
set(HQPCTL_HOST_SIM "${PROJECT_SOURCE_DIR}/build/host/bin/hqp_sim" CACHE FILEPATH
  "hqp_sim of a host build (preset host): records the frames the fw_control replay tests replay")
if(HQPCTL_TARGET_CORE STREQUAL "cortex-m7")
  set(_tick 1500000)
  set(_budget_stand 715000)       # measured 680,500
  set(_budget_push 1278000)       # measured 1,216,820
  set(_budget_three-legs 962000)  # measured 915,600
  set(_beyond_stand 0)
  set(_beyond_push 3)
  set(_beyond_three-legs 0)
  set(_slow 1000000)
else()
  set(_tick 2000000)
  set(_budget_stand 927000)        # measured 879,360
  set(_budget_push 1351000)        # measured 1,285,840
  set(_budget_three-legs 1421000)  # measured 1,352,500
  set(_beyond_stand 0)
  set(_beyond_push 274)
  set(_beyond_three-legs 24)
  set(_slow 1500000)
endif()
set(_qemu -M ${HQPCTL_QEMU_MACHINE} -nographic -semihosting-config enable=on,target=native
  -icount shift=1,sleep=off)
string(REPLACE ";" "|" _qemu "${_qemu}")
set(_rec_dir ${CMAKE_CURRENT_BINARY_DIR}/recordings)
file(MAKE_DIRECTORY ${_rec_dir})
if(NOT EXISTS ${HQPCTL_HOST_SIM})
  message(STATUS "fw_control replay tests: ${HQPCTL_HOST_SIM} does not exist yet "
    "(build the host preset first, as toolchain/test.sh does)")
endif()

function(_fw_control_test name timeout options)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DQEMU=${HQPCTL_QEMU} "-DQEMU_ARGS=${_qemu}"
      -DIMAGE=$<TARGET_FILE:fw_control> "-DOPTIONS=${options}" -DEXIT_CODE=0
      -DTIMEOUT=${timeout} -DLABEL=${name} ${ARGN}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fw_control.cmake)
  set_tests_properties(${name} PROPERTIES LABELS qemu TIMEOUT ${timeout})
endfunction()

foreach(_scenario stand push three-legs)
  set(_rec ${_rec_dir}/${_scenario}.rec)
  add_test(NAME fw_control_record_${_scenario}
    COMMAND ${HQPCTL_HOST_SIM} --scenario ${_scenario} --record ${_rec} --no-plot --no-timing
      --out ${_rec_dir}/out_${_scenario})
  set_tests_properties(fw_control_record_${_scenario} PROPERTIES LABELS qemu TIMEOUT 60
    FIXTURES_SETUP fw_control_rec_${_scenario})
  set(_extra "")
  if(_scenario STREQUAL "stand")
    set(_extra -DSIZE=${HQPCTL_ARM_SIZE})  # the sizes row with the stack high-water mark
  endif()
  _fw_control_test(fw_control_replay_${_scenario} 240
    "mode=replay|file=${_rec}|tick_instructions=${_tick}|tol_t=1|allow_beyond=${_beyond_${_scenario}}|budget=${_budget_${_scenario}}"
    -DPROFILE=${_rec_dir}/${_scenario}.profile.txt ${_extra})
  set_tests_properties(fw_control_replay_${_scenario} PROPERTIES FIXTURES_REQUIRED fw_control_rec_${_scenario})
endforeach()

# The overrun path: from step 100 on every controller step takes _slow more instructions
# (slow=, the image's test knob), longer than the tick: the image passes only if the first
# late step is >= 100, the robot is stopped at the 3rd consecutive late step
# (ControlTaskOptions::overrun_limit), the next step sends damping to every drive with the
# overrun fault latched, and the loop is disabled K + R steps later (supervision's bounds).
_fw_control_test(fw_control_overrun 120
  "mode=replay|file=${_rec_dir}/stand.rec|tick_instructions=${_tick}|tol_t=1|steps=320|slow=${_slow}|slow_from=100|expect_overrun_stop=1")
set_tests_properties(fw_control_overrun PROPERTIES FIXTURES_REQUIRED fw_control_rec_stand)

# ---- Processor in the loop (image/serial_link.h; host side host_sim/sim/pil.h) -------------
# The host build's hqp_sim (HQPCTL_HOST_SIM, as for the recordings above: CI builds the host
# preset first) runs the scenario with the robot side (MuJoCo, simulated drives, IMU stand-in)
# and this tree's fw_control as the controller in QEMU, CAN frames in SLCAN over UART 0, in
# lockstep. Bounds: the host scenario tests' (tests/host_sim/test_scenarios.cpp: stand tilt
# < 0.5 deg, height error < 3 mm; push tilt < 2 deg, height error < 10 mm). CI-length runs:
# stand 1.7 s (the rise from the crouch and 0.2 s after the scenario's 1.5 s settle time), push
# 1.3 s (the first push, +y at 1.0 s, and 0.2 s after it). Duration: QEMU's UART takes one
# character per round trip between its threads (~370 per cycle), ~80 ms of wall time per cycle on
# the shared 2-core machine: ~140 s for stand, ~105 s for push (TIMEOUT 400). The M4F runs stand
# only (CI time). The longer runs (stand 2 s, push 1.5 s, M4F push) are in firmware/README.md.
if(HQPCTL_TARGET_CORE STREQUAL "cortex-m7")
  set(_pil_target qemu-m7)
else()
  set(_pil_target qemu-m4f)
endif()
function(_fw_control_pil_test scenario duration max_tilt max_height_mm)
  set(_name fw_control_pil_${scenario})
  set(_args "--scenario|${scenario}|--duration|${duration}|--controller-on|${_pil_target}|--image|$<TARGET_FILE:fw_control>"
    "--qemu|${HQPCTL_QEMU}|--no-plot|--out|${CMAKE_CURRENT_BINARY_DIR}/pil_${scenario}")
  string(REPLACE ";" "|" _args "${_args}")
  add_test(NAME ${_name}
    COMMAND ${CMAKE_COMMAND} -DHOST_SIM=${HQPCTL_HOST_SIM} "-DARGS=${_args}" -DMAX_TILT_DEG=${max_tilt}
      -DMAX_HEIGHT_MM=${max_height_mm} -DTIMEOUT=380 -DLABEL=${_name}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_pil.cmake)
  set_tests_properties(${_name} PROPERTIES LABELS "qemu;pil" TIMEOUT 400)
endfunction()
_fw_control_pil_test(stand 1.7 0.5 3)
if(HQPCTL_TARGET_CORE STREQUAL "cortex-m7")
  _fw_control_pil_test(push 1.3 2 10)
endif()
# A silent image: the image in mode=held (it never touches the UART) behind the link; hqp_sim
# must end with the lockstep timeout (1 s) and kill QEMU (~2 s).
set(_args "--scenario|stand|--controller-on|${_pil_target}|--image|$<TARGET_FILE:fw_control>|--qemu|${HQPCTL_QEMU}"
  "--qemu-icount|shift=1,sleep=off|--image-args|mode=held steps=1000000|--timeout-ms|1000|--no-plot"
  "--out|${CMAKE_CURRENT_BINARY_DIR}/pil_silent")
string(REPLACE ";" "|" _args "${_args}")
add_test(NAME fw_control_pil_silent_image
  COMMAND ${CMAKE_COMMAND} -DHOST_SIM=${HQPCTL_HOST_SIM} "-DARGS=${_args}"
    "-DEXPECT_ERROR=QEMU killed.*the other side is silent" -DTIMEOUT=30 -DLABEL=fw_control_pil_silent_image
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_pil.cmake)
set_tests_properties(fw_control_pil_silent_image PROPERTIES LABELS "qemu;pil" TIMEOUT 40)
