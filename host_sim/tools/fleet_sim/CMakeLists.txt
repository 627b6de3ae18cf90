# fleet_sim: the unicycle fleet (core/mpc UnicycleFleet, HQP-MPC) against nonlinear unicycles
# integrated by RK4; CSV, PNG plots and an animated GIF / frame strip (gnuplot). Host only.
add_executable(fleet_sim main.cpp)
target_include_directories(fleet_sim PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fleet_sim PRIVATE hqpctl_mpc hqpctl_warnings)
target_compile_definitions(fleet_sim PRIVATE
  HQPCTL_FLEET_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/host_sim/scripts/plot_fleet.gp")
