# tests/qp: the dense QP solver. Data (Maros-Meszaros JSON) comes from tests/data.
find_package(nlohmann_json 3 REQUIRED)

hqpctl_add_test(NAME test_qp
  SOURCES test_kkt_random.cpp test_brute_force.cpp test_degenerate.cpp test_warm_start.cpp
          test_alloc.cpp test_timing.cpp
  LIBS hqpctl_qp TIMEOUT 120)

hqpctl_add_test(NAME test_qp_maros_meszaros SOURCES test_maros_meszaros.cpp
  LIBS hqpctl_qp nlohmann_json::nlohmann_json TIMEOUT 120)
target_compile_definitions(test_qp_maros_meszaros PRIVATE
  HQPCTL_MM_DIR="${HQPCTL_TEST_DATA_DIR}/maros_meszaros")
