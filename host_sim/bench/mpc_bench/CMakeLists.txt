# mpc_bench: per-step times of core/mpc (quadrotor benchmark, quadrotor against horizon, the
# unicycle fleet against N). Thread CPU time; heap allocations per step.
find_package(nlohmann_json 3 REQUIRED)
add_executable(mpc_bench mpc_bench.cpp)
target_include_directories(mpc_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/mpc)
target_link_libraries(mpc_bench PRIVATE hqpctl_mpc hqpctl_alloc_counter nlohmann_json::nlohmann_json hqpctl_warnings)
target_compile_definitions(mpc_bench PRIVATE HQPCTL_MPC_DATA="${PROJECT_SOURCE_DIR}/tests/data/mpc_quadrotor")
