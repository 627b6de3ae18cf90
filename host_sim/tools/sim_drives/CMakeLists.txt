# sim_drives: the simulated robot (plant, MIT-mode drives, IMU stand-in) as its own process on
# a SocketCAN interface. Host only, needs MuJoCo.
if(TARGET hqpctl_sim)
  add_executable(sim_drives main.cpp)
  target_link_libraries(sim_drives PRIVATE hqpctl_sim hqpctl_warnings)
endif()
