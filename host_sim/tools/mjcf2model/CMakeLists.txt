# mjcf2model: MJCF -> constexpr C++ robot description (core/model/robots/*.h). Host only.
# The conversion (mjcf_convert.cpp) is a library of its own: tests/fuzz runs it too.
add_library(hqpctl_mjcf_convert STATIC mjcf_convert.cpp)
target_include_directories(hqpctl_mjcf_convert PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hqpctl_mjcf_convert PUBLIC hqpctl_mujoco PRIVATE hqpctl_warnings)
add_executable(mjcf2model mjcf2model.cpp)
target_link_libraries(mjcf2model PRIVATE hqpctl_mjcf_convert hqpctl_warnings)

# `cmake --build <dir> --target regenerate_robot_headers` rewrites the committed headers.
set(_models ${PROJECT_SOURCE_DIR}/host_sim/models)
set(_robots ${PROJECT_SOURCE_DIR}/core/model/robots)
add_custom_target(regenerate_robot_headers
  COMMAND mjcf2model ${_models}/quadruped.xml ${_robots}/quadruped.h Quadruped host_sim/models/quadruped.xml
  COMMAND mjcf2model ${_models}/humanoid.xml ${_robots}/humanoid.h Humanoid host_sim/models/humanoid.xml
  DEPENDS mjcf2model VERBATIM)
