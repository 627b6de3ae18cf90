# Tests of core/hqp. The references (brute force, SVD cascades, plain QPs in the original
# variables) live in the test sources and share no code with core/hqp.
find_package(nlohmann_json 3 REQUIRED)
add_library(hqpctl_hqp_test_refs STATIC dense_stack.cpp reference_hqp.cpp)
target_include_directories(hqpctl_hqp_test_refs PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hqpctl_hqp_test_refs PUBLIC hqpctl_hqp hqpctl_warnings)

hqpctl_add_test(NAME test_hqp_lq SOURCES test_rank_revealing_lq.cpp LIBS hqpctl_hqp TIMEOUT 60)
target_sources(hqpctl_hqp_test_refs PRIVATE solver_fixture.cpp)

hqpctl_add_test(NAME test_hqp_equality SOURCES test_hqp_equality.cpp
  LIBS hqpctl_hqp_test_refs TIMEOUT 120)
hqpctl_add_test(NAME test_hqp_brute_force SOURCES test_hqp_brute_force.cpp
  LIBS hqpctl_hqp_test_refs TIMEOUT 120)
hqpctl_add_test(NAME test_hqp_examples SOURCES test_hqp_examples.cpp test_hqp_doc_figures.cpp
  LIBS hqpctl_hqp_test_refs TIMEOUT 60)
hqpctl_add_test(NAME test_hqp_qp_reference SOURCES test_hqp_qp_reference.cpp
  LIBS hqpctl_hqp_test_refs TIMEOUT 120)
hqpctl_add_test(NAME test_hqp_priority SOURCES test_hqp_priority.cpp
  LIBS hqpctl_hqp_test_refs TIMEOUT 120)
hqpctl_add_test(NAME test_hqp_stopped_level SOURCES test_hqp_stopped_level.cpp
  LIBS hqpctl_hqp_test_refs TIMEOUT 60)
# The adversarial campaign: generator, independent certificate, driver; a CI test (10^4 cases)
# and a program for long runs (hqp_campaign --cases N --seed S).
add_library(hqpctl_hqp_campaign STATIC adversarial_hqp.cpp hqp_certificate.cpp hqp_campaign.cpp
  qp_oracle.cpp)
target_include_directories(hqpctl_hqp_campaign PRIVATE ${PROJECT_SOURCE_DIR}/tests/qp)
target_link_libraries(hqpctl_hqp_campaign PUBLIC hqpctl_hqp_test_refs hqpctl_alloc_counter)
hqpctl_add_test(NAME test_hqp_adversarial SOURCES test_hqp_adversarial.cpp
  LIBS hqpctl_hqp_campaign TIMEOUT 120)
add_executable(hqp_campaign hqp_campaign_main.cpp)
target_include_directories(hqp_campaign PRIVATE ${PROJECT_SOURCE_DIR}/tests/qp)
target_link_libraries(hqp_campaign PRIVATE hqpctl_hqp_campaign hqpctl_warnings
  nlohmann_json::nlohmann_json)
# Warm paths (kUnchanged reuse, active-set re-checks) vs cold solves and the certificate: ~2 s.
hqpctl_add_test(NAME test_hqp_warm SOURCES test_hqp_warm.cpp
  LIBS hqpctl_hqp_campaign TIMEOUT 30)
hqpctl_add_test(NAME test_hqp_realtime SOURCES test_hqp_realtime.cpp
  LIBS hqpctl_hqp hqpctl_alloc_counter TIMEOUT 60)

# hqp_solve on HQP files (host tool, exit codes and printed numbers).
if(TARGET hqp_solve)
  add_test(NAME hqp_solve.hqp_files
    COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:hqp_solve> -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_hqp_solve.cmake)
  set_tests_properties(hqp_solve.hqp_files PROPERTIES TIMEOUT 60)
endif()

# Reproducer of a core/qp defect found by the HQP references (see the test's comment).
hqpctl_add_test(NAME test_hqp_qp_repro SOURCES test_hqp_qp_repro.cpp
  LIBS hqpctl_qp nlohmann_json::nlohmann_json TIMEOUT 30)
target_compile_definitions(test_hqp_qp_repro PRIVATE HQP_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")

# A solver in never-zeroed memory (as in a heap-allocated controller) on a controller stack
# that once made core/qp read and write out of bounds: same result as a zeroed one.
hqpctl_add_test(NAME test_hqp_garbage_workspace SOURCES test_hqp_garbage_workspace.cpp
  LIBS hqpctl_hqp nlohmann_json::nlohmann_json TIMEOUT 30)
target_compile_definitions(test_hqp_garbage_workspace PRIVATE
  HQP_WBC_DATA="${PROJECT_SOURCE_DIR}/tests/wbc/data")
