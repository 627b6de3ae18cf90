# core/model: fixed-size floating-base rigid-body dynamics (see README.md). Eigen only.
add_library(hqpctl_model STATIC kinematics.cpp dynamics.cpp centroidal.cpp)
target_include_directories(hqpctl_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hqpctl_model PUBLIC hqpctl_target_rules)
