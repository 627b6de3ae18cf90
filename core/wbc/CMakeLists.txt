# core/wbc: whole-body control of the quadruped as a hierarchical QP (task library, controller,
# reference generator). Compiled for float and double (explicit instantiations in the .cpp files).
add_library(hqpctl_wbc STATIC
  stack_config.cpp
  wbc_status.cpp
  tasks/contact_tasks.cpp
  tasks/motion_tasks.cpp
  wbc_controller.cpp
  reference_generator.cpp
  balance/wrench_distribution.cpp
)
target_include_directories(hqpctl_wbc PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hqpctl_wbc PUBLIC hqpctl_target_rules)
# The HQP (and through it the QP solver): core/hqp is added before core/wbc (alphabetical).
if(TARGET hqpctl_hqp)
  target_link_libraries(hqpctl_wbc PUBLIC hqpctl_hqp)
endif()
# core/model for model_adapter.h (header-only glue; the task library itself does not need it).
if(TARGET hqpctl_model)
  target_link_libraries(hqpctl_wbc PUBLIC hqpctl_model)
endif()

# The paper's passivity-based multi-contact balancing controller (passivity/README.md).
add_library(hqpctl_wbc_passivity STATIC passivity/passivity_core.cpp)
target_include_directories(hqpctl_wbc_passivity PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hqpctl_wbc_passivity PUBLIC hqpctl_wbc hqpctl_model hqpctl_hqp hqpctl_target_rules)

# The inverse-dynamics HQP for any robot and contact set (id_hqp/, README.md "Inverse-dynamics
# HQP for any robot"): the size-erased core and its task library, float and double.
add_library(hqpctl_wbc_id_hqp STATIC
  id_hqp/id_hqp_core.cpp
  id_hqp/tasks/registry.cpp
  id_hqp/tasks/frame_task.cpp
  id_hqp/tasks/com_task.cpp
  id_hqp/tasks/posture_task.cpp
  id_hqp/tasks/regularization_task.cpp
)
target_include_directories(hqpctl_wbc_id_hqp PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hqpctl_wbc_id_hqp PUBLIC hqpctl_wbc hqpctl_model hqpctl_hqp hqpctl_target_rules)
