# Tests of the host tools' own parsing (host_sim/tools): the hqp_solve file loaders.
if(NOT TARGET hqp_solve_files)
  return()
endif()
hqpctl_add_test(NAME test_hqp_solve_files SOURCES test_hqp_solve_files.cpp LIBS hqp_solve_files TIMEOUT 60)
# The loaders report malformed input by exception (host tool): the test catches them.
set_source_files_properties(test_hqp_solve_files.cpp PROPERTIES COMPILE_OPTIONS "-fexceptions;-frtti")
if(TARGET hqpctl_mjcf_convert)
  hqpctl_add_test(NAME test_mjcf_convert SOURCES test_mjcf_convert.cpp LIBS hqpctl_mjcf_convert
    LABELS mujoco TIMEOUT 60)
  set_source_files_properties(test_mjcf_convert.cpp PROPERTIES COMPILE_OPTIONS "-fexceptions;-frtti")
endif()
