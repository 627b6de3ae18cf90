# mjcf2model: MJCF -> constexpr C++ robot description (core/model/robots/*.h). Host only.
add_executable(mjcf2model mjcf2model.cpp)
target_link_libraries(mjcf2model PRIVATE hqpctl_mujoco hqpctl_warnings)

# `cmake --build <dir> --target regenerate_robot_headers` rewrites the committed headers.
set(_models ${PROJECT_SOURCE_DIR}/host_sim/models)
set(_robots ${PROJECT_SOURCE_DIR}/core/model/robots)
add_custom_target(regenerate_robot_headers
  COMMAND mjcf2model ${_models}/quadruped.xml ${_robots}/quadruped.h Quadruped host_sim/models/quadruped.xml
  COMMAND mjcf2model ${_models}/humanoid.xml ${_robots}/humanoid.h Humanoid host_sim/models/humanoid.xml
  DEPENDS mjcf2model VERBATIM)
