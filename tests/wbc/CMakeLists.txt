# Tests of core/wbc. Unit tests need nothing but the library; the standing and closed-loop tests
# use MuJoCo 2.2.2 (Debian's libmujoco-dev) as an independent model and as the plant.
hqpctl_add_test(NAME test_wbc_units SOURCES test_wbc_units.cpp test_wbc_reference_generator.cpp
                test_wbc_doc_figures.cpp
                LIBS hqpctl_wbc TIMEOUT 60)

add_library(hqpctl_wbc_mujoco_support STATIC mujoco_quadruped.cpp)
target_include_directories(hqpctl_wbc_mujoco_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hqpctl_wbc_mujoco_support PUBLIC hqpctl_wbc hqpctl_mujoco hqpctl_warnings)
target_compile_definitions(hqpctl_wbc_mujoco_support PUBLIC
  HQPCTL_QUADRUPED_XML="${PROJECT_SOURCE_DIR}/host_sim/models/quadruped.xml")

if(TARGET hqpctl_wbc_mujoco_support)
  hqpctl_add_test(NAME test_wbc_standing SOURCES test_wbc_standing.cpp
                  LIBS hqpctl_wbc_mujoco_support TIMEOUT 60)
endif()

# core/estimation against MuJoCo's truth under the whole-body controller (~3 s per case).
if(TARGET hqpctl_wbc_mujoco_support AND TARGET hqpctl_estimation)
  hqpctl_add_test(NAME test_base_estimator SOURCES test_base_estimator.cpp
                  LIBS hqpctl_wbc_mujoco_support hqpctl_estimation LABELS mujoco TIMEOUT 120)
endif()
if(TARGET hqpctl_wbc_mujoco_support)
  hqpctl_add_test(NAME test_wbc_closed_loop SOURCES test_wbc_closed_loop.cpp
                  LIBS hqpctl_wbc_mujoco_support LABELS mujoco TIMEOUT 120)
endif()

# The paper's passivity-based balancing controller on the humanoid (core/wbc/passivity).
# Each < 1 s (Release), < 5 s under ASan (host-debug).
hqpctl_add_test(NAME test_passivity_units SOURCES test_passivity_units.cpp
                LIBS hqpctl_wbc_passivity TIMEOUT 30)
hqpctl_add_test(NAME test_passivity_controller SOURCES test_passivity_controller.cpp
                LIBS hqpctl_wbc_passivity TIMEOUT 30)
if(TARGET hqpctl_mujoco)
  hqpctl_add_test(NAME test_passivity_closed_loop SOURCES test_passivity_closed_loop.cpp
                  LIBS hqpctl_wbc_passivity hqpctl_mujoco LABELS mujoco TIMEOUT 60)  # ~6 s CPU; ~6 s ASan (0.05 s runs)
  target_compile_definitions(test_passivity_closed_loop PRIVATE
    HQPCTL_HUMANOID_XML="${PROJECT_SOURCE_DIR}/host_sim/models/humanoid.xml")
endif()

# core/wbc/balance: contact model, activation ramp and the distribution QP (5)-(7) against
# references computed in the test (Newton-Euler, KKT certificate). ~0.3 s (Release), ~7 s CPU
# under ASan (host-debug).
hqpctl_add_test(NAME test_wrench_distribution SOURCES test_wrench_distribution.cpp
                LIBS hqpctl_wbc TIMEOUT 60)

# The inverse-dynamics HQP for any robot (core/wbc/id_hqp) on the humanoid: static equilibrium
# (Newton-Euler), the dynamics against MuJoCo's M, bias and Jacobians, heap, bad input, float.
if(TARGET hqpctl_mujoco)
  hqpctl_add_test(NAME test_id_hqp SOURCES test_id_hqp.cpp
                  LIBS hqpctl_wbc_id_hqp hqpctl_wbc_passivity hqpctl_mujoco TIMEOUT 30)
  target_compile_definitions(test_id_hqp PRIVATE
    HQPCTL_HUMANOID_XML="${PROJECT_SOURCE_DIR}/host_sim/models/humanoid.xml")
endif()
# The humanoid on both soles under the ID-HQP in MuJoCo: 5 s stand, 4 s push, 3 s CoM shift,
# 2 s float (each 0.5-1.5 s CPU, Release); 0.1 s each under ASan (host-debug, < 0.5 s each).
if(TARGET hqpctl_mujoco)
  hqpctl_add_test(NAME test_id_hqp_closed_loop SOURCES test_id_hqp_closed_loop.cpp
                  LIBS hqpctl_wbc_id_hqp hqpctl_wbc_passivity hqpctl_mujoco LABELS mujoco TIMEOUT 60)
  target_compile_definitions(test_id_hqp_closed_loop PRIVATE
    HQPCTL_HUMANOID_XML="${PROJECT_SOURCE_DIR}/host_sim/models/humanoid.xml")
endif()
# The quadruped on the generic ID-HQP with the quadruped closed-loop tests' criteria (4 tests,
# 0.4-1.5 s CPU each; 0.1 s of standing per test under ASan, < 0.3 s each).
if(TARGET hqpctl_wbc_mujoco_support)
  hqpctl_add_test(NAME test_id_hqp_quadruped SOURCES test_id_hqp_quadruped.cpp
                  LIBS hqpctl_wbc_id_hqp hqpctl_wbc_mujoco_support LABELS mujoco TIMEOUT 60)
endif()
