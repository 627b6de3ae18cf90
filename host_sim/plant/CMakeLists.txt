# MuJoCo plant (host only; hqpctl_mujoco is found once in the top-level CMakeLists.txt).
add_library(hqpctl_plant STATIC mujoco_plant.cpp)
target_include_directories(hqpctl_plant PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hqpctl_plant PUBLIC hqpctl_mujoco PRIVATE hqpctl_warnings)

# Optional headless rendering (EGL on Mesa's surfaceless platform + libOpenGL).
find_path(HQPCTL_EGL_INCLUDE_DIR EGL/egl.h)
find_library(HQPCTL_EGL_LIBRARY EGL)
find_library(HQPCTL_OPENGL_LIBRARY OpenGL)
if(HQPCTL_EGL_INCLUDE_DIR AND HQPCTL_EGL_LIBRARY AND HQPCTL_OPENGL_LIBRARY)
  # The PNG writer deflates with Debian's zlib (zlib1g-dev, installed by toolchain/setup.sh).
  find_package(ZLIB REQUIRED)
  add_library(hqpctl_plant_render STATIC offscreen_renderer.cpp)
  target_include_directories(hqpctl_plant_render PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${HQPCTL_EGL_INCLUDE_DIR})
  target_link_libraries(hqpctl_plant_render PUBLIC hqpctl_plant ${HQPCTL_EGL_LIBRARY} ${HQPCTL_OPENGL_LIBRARY}
    PRIVATE ZLIB::ZLIB hqpctl_warnings)
else()
  message(STATUS "hqp_sim: no EGL/libOpenGL (libegl-dev, libopengl-dev): built without --render")
endif()
