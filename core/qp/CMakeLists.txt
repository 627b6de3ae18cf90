# core/qp: dense, allocation-free active-set QP solver (Goldfarb-Idnani dual active set with
# proximal-point iterations for semidefinite P). One compiled algorithm per scalar; x86-64
# hosts (GCC) add an AVX2 copy chosen at run time (solver_core_avx2.cpp, bit-identical).
add_library(hqpctl_qp STATIC status.cpp solver_core.cpp)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU"
   AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  target_sources(hqpctl_qp PRIVATE solver_core_avx2.cpp)
  set_source_files_properties(solver_core_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2")
endif()
target_include_directories(hqpctl_qp PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hqpctl_qp PUBLIC hqpctl_linalg hqpctl_target_rules)
