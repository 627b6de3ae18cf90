# MuJoCo plant (host only). Debian's libmujoco-dev CMake config needs qhull and GL dev packages
# to generate; a plain find_path/find_library needs neither.
find_path(HQPCTL_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(HQPCTL_MUJOCO_LIBRARY mujoco)
if(NOT HQPCTL_MUJOCO_INCLUDE_DIR OR NOT HQPCTL_MUJOCO_LIBRARY)
  message(WARNING "MuJoCo not found (apt-get install libmujoco-dev): no simulation is built")
  return()
endif()
if(NOT TARGET hqpctl_mujoco)
  add_library(hqpctl_mujoco INTERFACE)
  target_include_directories(hqpctl_mujoco SYSTEM INTERFACE ${HQPCTL_MUJOCO_INCLUDE_DIR})
  target_link_libraries(hqpctl_mujoco INTERFACE ${HQPCTL_MUJOCO_LIBRARY})
endif()

add_library(hqpctl_plant STATIC mujoco_plant.cpp)
target_include_directories(hqpctl_plant PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hqpctl_plant PUBLIC hqpctl_mujoco PRIVATE hqpctl_warnings)
