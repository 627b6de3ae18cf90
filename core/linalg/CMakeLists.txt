# Header-only dense kernels shared by core/qp and core/hqp (Eigen-free, allocation-free).
add_library(hqpctl_linalg INTERFACE)
target_include_directories(hqpctl_linalg INTERFACE ${PROJECT_SOURCE_DIR})
