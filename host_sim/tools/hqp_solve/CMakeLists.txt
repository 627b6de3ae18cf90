# hqp_solve: solve a QP (or, with the HQP extension, a hierarchical QP) given as JSON.
# Host only: nlohmann-json, heap and exceptions allowed. Every .cpp in this folder is part of
# the tool, so the HQP file support (run_hqp_file, see hqp_file.h) drops in as new files.
# Everything but main.cpp is also an object library (hqp_solve_files: the file loaders), so
# tests link the loaders without the tool's main(). OBJECT, not STATIC: main.cpp's weak
# run_hqp_file must not keep the linker from taking the real one out of an archive.
find_package(nlohmann_json 3 REQUIRED)
file(GLOB _hqp_solve_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM _hqp_solve_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
# The core libraries carry -fno-exceptions -fno-rtti in their usage requirements (target
# rules); nlohmann-json needs exceptions. Source-file options come after the target's on the
# command line, so they win here, in this host-only tool only.
set_source_files_properties(${_hqp_solve_sources} main.cpp PROPERTIES COMPILE_OPTIONS "-fexceptions;-frtti")
add_library(hqp_solve_files OBJECT ${_hqp_solve_sources})
target_include_directories(hqp_solve_files PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hqp_solve_files PUBLIC hqpctl_qp nlohmann_json::nlohmann_json hqpctl_warnings)
if(TARGET hqpctl_hqp)
  target_link_libraries(hqp_solve_files PUBLIC hqpctl_hqp)
endif()
add_executable(hqp_solve main.cpp)
target_link_libraries(hqp_solve PRIVATE hqp_solve_files)
