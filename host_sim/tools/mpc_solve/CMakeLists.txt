# mpc_solve: solve one linear (LTI or LTV) MPC problem given as JSON (format: core/mpc/README.md).
# Host only: nlohmann-json, heap and exceptions allowed in this tool (not in core/).
find_package(nlohmann_json 3 REQUIRED)
add_executable(mpc_solve main.cpp)
set_source_files_properties(main.cpp PROPERTIES COMPILE_OPTIONS "-fexceptions;-frtti")
target_include_directories(mpc_solve PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(mpc_solve PRIVATE hqpctl_mpc nlohmann_json::nlohmann_json hqpctl_warnings)
