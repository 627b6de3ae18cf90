# tests/qp/adversarial: the adversarial QP campaign (generator, independent long-double oracle,
# verdicts). The generator and oracle share no code with core/qp or core/linalg; judge.cpp is
# the only file that includes core/qp (the system under test). See README.md.
find_package(Threads REQUIRED)

add_library(hqpctl_qp_adversarial STATIC
  oracle.cpp feasibility.cpp gen_common.cpp gen_conditioning.cpp gen_infeasible.cpp
  gen_scaling.cpp gen_unbounded.cpp gen_nonconvex.cpp gen_degenerate.cpp gen_invalid.cpp
  gen_warm.cpp generator.cpp judge.cpp dump.cpp campaign.cpp)
target_include_directories(hqpctl_qp_adversarial PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hqpctl_qp_adversarial PUBLIC hqpctl_qp Threads::Threads PRIVATE hqpctl_warnings)

# Strict mode: the CI test fails unless the issue's targets hold (0 wrong-optimal, 0
# false-infeasible, 0 crash-or-NaN, 0 over-iteration-bound, >= 99.9% agree). OFF: the test
# runs the same cases and prints the same table, but only the harness's own checks can fail
# (core/qp does not meet the targets yet). The lead turns it on with
#   cmake --preset host -DHQPCTL_QP_CAMPAIGN_STRICT=ON
option(HQPCTL_QP_CAMPAIGN_STRICT "qp campaign CI test fails unless core/qp meets the issue's targets" OFF)

# Cases per family in the CI test: 1,200 x 9 = 10,800 (sanitizer builds: 150 x 9).
if(HQPCTL_SANITIZE)
  set(_campaign_ci_cases 150)
else()
  set(_campaign_ci_cases 1200)
endif()

hqpctl_add_test(NAME test_qp_adversarial SOURCES test_adversarial.cpp
  LIBS hqpctl_qp_adversarial nlohmann_json::nlohmann_json LABELS qp_campaign TIMEOUT 300)
target_compile_definitions(test_qp_adversarial PRIVATE
  HQPCTL_QP_CAMPAIGN_STRICT=$<BOOL:${HQPCTL_QP_CAMPAIGN_STRICT}>
  HQPCTL_QP_CAMPAIGN_CI_CASES=${_campaign_ci_cases})

# Long-run driver: build/<preset>/bin/qp_campaign --help
add_executable(qp_campaign qp_campaign.cpp)
target_link_libraries(qp_campaign PRIVATE hqpctl_qp_adversarial hqpctl_warnings)
