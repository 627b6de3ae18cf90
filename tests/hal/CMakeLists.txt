# tests/hal: unit tests of every hal part (fast, in-process) and the vcan0 checks (one binary
# run once inside the vcan runner: natively or in User-Mode Linux; see tests/support/vcan).
find_package(Threads REQUIRED)
hqpctl_add_test(NAME test_hal
  SOURCES test_can_buses.cpp test_mit.cpp test_odrive.cpp test_supervision.cpp test_sim_drive.cpp
          test_dbc.cpp test_codec_domain.cpp test_feedback_check.cpp test_slcan.cpp test_can_timing.cpp
  LIBS hqpctl_hal hqpctl_hal_sim hqpctl_hal_linux Threads::Threads
  TIMEOUT 60)
if(HQPCTL_SANITIZE)
  target_compile_options(test_hal PRIVATE -fsanitize=float-cast-overflow)  # see hal/CMakeLists.txt
endif()
target_compile_definitions(test_hal PRIVATE HQPCTL_MIT_DBC="${CMAKE_CURRENT_SOURCE_DIR}/../../hal/dbc/quadruped_mit.dbc")

if(TARGET hqpctl_hal_linux)
  # Not hqpctl_add_test: every ctest entry would boot its own UML (~5 s each). One binary does
  # every vcan check in one boot and prints a line per check.
  add_executable(hal_vcan_checks vcan_checks.cpp)
  target_link_libraries(hal_vcan_checks PRIVATE hqpctl_hal hqpctl_hal_linux hqpctl_hal_sim hqpctl_warnings)
  set(_runner ${CMAKE_CURRENT_SOURCE_DIR}/../support/vcan/run_with_vcan.sh)
  add_test(NAME hal.vcan COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/vcan_suite.sh ${_runner} $<TARGET_FILE:hal_vcan_checks>)
  # RESOURCE_LOCK: on the native route every vcan test shares the host's one vcan0 (and this
  # one takes it down and changes its queue), so they must not run at the same time.
  set(_env "HQPCTL_UML_MODULES=net/sched/sch_netem.ko")
  if(HQPCTL_SANITIZE)
    # ASan aborts inside UML ("shadow memory range interleaves with an existing mapping"):
    # natively the sanitized checks run, in UML they are skipped.
    list(APPEND _env "HQPCTL_VCAN_NO_UML=sanitizer build (ASan shadow memory cannot be mapped in UML)")
  endif()
  set_tests_properties(hal.vcan PROPERTIES LABELS vcan TIMEOUT 150 SKIP_RETURN_CODE 77
    RESOURCE_LOCK vcan0 ENVIRONMENT "${_env}")
  # The runner's skip contract (no boot: fast, so no vcan label).
  add_test(NAME hal.vcan_runner_skips
    COMMAND ${CMAKE_COMMAND} -DRUNNER=${_runner} -P ${CMAKE_CURRENT_SOURCE_DIR}/runner_skips.cmake)
  set_tests_properties(hal.vcan_runner_skips PROPERTIES TIMEOUT 30)
endif()
