# hal/linux: SocketCAN backend. Linux host only (never part of a target image).
if(HQPCTL_HOST AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_library(hqpctl_hal_linux STATIC socketcan_bus.cpp)
  target_include_directories(hqpctl_hal_linux PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(hqpctl_hal_linux PUBLIC hqpctl_hal_can hqpctl_warnings)
endif()
