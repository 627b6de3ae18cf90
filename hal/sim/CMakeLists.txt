# hal/sim: simulated MIT-mode drive (host side; heap-free anyway, usable on any CanBus).
if(HQPCTL_HOST)
  add_library(hqpctl_hal_sim STATIC sim_mit_drive.cpp)
  target_include_directories(hqpctl_hal_sim PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(hqpctl_hal_sim PUBLIC hqpctl_hal_mit hqpctl_warnings)
endif()
