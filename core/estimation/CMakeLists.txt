# core/estimation: the floating base's state from IMU and leg kinematics (base_estimator.h).
# Eigen only; float and double (explicit instantiations).
add_library(hqpctl_estimation STATIC base_estimator.cpp)
target_include_directories(hqpctl_estimation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hqpctl_estimation PUBLIC hqpctl_target_rules)
