# mjcf2model: MJCF -> constexpr C++ robot description (core/model/robots/*.h). Host only.
# MuJoCo by find_path/find_library: Debian's CMake config wants qhull and GL dev packages.
find_path(HQPCTL_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(HQPCTL_MUJOCO_LIBRARY mujoco)
if(NOT HQPCTL_MUJOCO_INCLUDE_DIR OR NOT HQPCTL_MUJOCO_LIBRARY)
  message(WARNING "MuJoCo (libmujoco-dev) not found: mjcf2model and the model tests are skipped")
  return()
endif()
if(NOT TARGET hqpctl_mujoco)
  add_library(hqpctl_mujoco INTERFACE IMPORTED GLOBAL)
  target_include_directories(hqpctl_mujoco SYSTEM INTERFACE ${HQPCTL_MUJOCO_INCLUDE_DIR})
  target_link_libraries(hqpctl_mujoco INTERFACE ${HQPCTL_MUJOCO_LIBRARY})
endif()
add_executable(mjcf2model mjcf2model.cpp)
target_link_libraries(mjcf2model PRIVATE hqpctl_mujoco hqpctl_warnings)

# `cmake --build <dir> --target regenerate_robot_headers` rewrites the committed headers.
set(_models ${PROJECT_SOURCE_DIR}/host_sim/models)
set(_robots ${PROJECT_SOURCE_DIR}/core/model/robots)
add_custom_target(regenerate_robot_headers
  COMMAND mjcf2model ${_models}/quadruped.xml ${_robots}/quadruped.h Quadruped host_sim/models/quadruped.xml
  COMMAND mjcf2model ${_models}/humanoid.xml ${_robots}/humanoid.h Humanoid host_sim/models/humanoid.xml
  DEPENDS mjcf2model VERBATIM)
