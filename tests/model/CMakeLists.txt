# core/model against MuJoCo (the oracle). Host only; needs libmujoco-dev.
add_library(hqpctl_mujoco_oracle STATIC mujoco_oracle.cpp)
target_link_libraries(hqpctl_mujoco_oracle PUBLIC hqpctl_mujoco hqpctl_test_support hqpctl_warnings)
target_include_directories(hqpctl_mujoco_oracle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

set(_models_dir ${PROJECT_SOURCE_DIR}/host_sim/models)
hqpctl_add_test(NAME test_model_quadruped SOURCES test_quadruped.cpp
  LIBS hqpctl_model hqpctl_mujoco_oracle LABELS mujoco TIMEOUT 120)
target_compile_definitions(test_model_quadruped PRIVATE HQPCTL_MODELS_DIR="${_models_dir}")
hqpctl_add_test(NAME test_model_humanoid SOURCES test_humanoid.cpp
  LIBS hqpctl_model hqpctl_mujoco_oracle LABELS mujoco TIMEOUT 120)
target_compile_definitions(test_model_humanoid PRIVATE HQPCTL_MODELS_DIR="${_models_dir}")

hqpctl_add_test(NAME test_model_errors SOURCES test_errors.cpp LIBS hqpctl_model TIMEOUT 60)

# Generated headers are up to date: regenerate into the build tree and compare.
if(TARGET mjcf2model)
  foreach(_robot quadruped:Quadruped humanoid:Humanoid)
    string(REPLACE ":" ";" _pair ${_robot})
    list(GET _pair 0 _file)
    list(GET _pair 1 _struct)
    add_test(NAME model.generated_header_${_file}
      COMMAND ${CMAKE_COMMAND} -DGEN=$<TARGET_FILE:mjcf2model> -DXML=${_models_dir}/${_file}.xml
              -DSTRUCT=${_struct} -DDISPLAY=host_sim/models/${_file}.xml
              -DCOMMITTED=${PROJECT_SOURCE_DIR}/core/model/robots/${_file}.h
              -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${_file}.h -P ${CMAKE_CURRENT_SOURCE_DIR}/check_header.cmake)
    set_tests_properties(model.generated_header_${_file} PROPERTIES LABELS mujoco TIMEOUT 60)
  endforeach()
  # Unsupported MJCF is refused with a clear message, not silently mis-converted.
  foreach(_bad "ball_joint:ball joints" "joint_anchor:anchor off the body origin")
    string(REPLACE ":" ";" _pair "${_bad}")
    list(GET _pair 0 _file)
    list(GET _pair 1 _expect)
    add_test(NAME model.mjcf2model_rejects_${_file}
      COMMAND ${CMAKE_COMMAND} -DGEN=$<TARGET_FILE:mjcf2model> -DXML=${CMAKE_CURRENT_SOURCE_DIR}/bad_mjcf/${_file}.xml
              -DOUT=${CMAKE_CURRENT_BINARY_DIR}/bad_${_file}.h "-DEXPECT=${_expect}"
              -P ${CMAKE_CURRENT_SOURCE_DIR}/check_rejects.cmake)
    set_tests_properties(model.mjcf2model_rejects_${_file} PROPERTIES LABELS mujoco TIMEOUT 60)
  endforeach()
endif()
