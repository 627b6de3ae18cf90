#pragma once
// The embedded-MPC benchmark problem of tests/data/mpc_quadrotor (its README gives the exact
// problem and protocol): the model and one closed loop (NH knot points), read from the JSON.
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace hqpctl::test {

struct QuadrotorBenchmark {
  bool ok = false;
  int nh = 0;  ///< knot points: horizon P = nh - 1
  double A[12][12], B[12][4], Q[12][12], R[4][4], Pf[12][12];
  double umin = 0, umax = 0;
  double x0[12];
  std::vector<std::vector<double>> states;    ///< measured_states[k] (12)
  std::vector<std::vector<double>> u0_exact;  ///< (4)
  std::vector<std::vector<double>> U_exact;   ///< all inputs of step k's optimum (4 (nh - 1))
};

inline nlohmann::json read_json(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return nlohmann::json::parse(ss.str(), nullptr, false);
}

inline QuadrotorBenchmark load_quadrotor(const char* dir, int nh) {
  QuadrotorBenchmark b;
  const nlohmann::json m = read_json(std::string(dir) + "/model.json");
  const nlohmann::json c = read_json(std::string(dir) + "/closed_loop_N" + std::to_string(nh) + ".json");
  if (m.is_discarded() || c.is_discarded()) return b;
  auto mat = [&](const char* key, double* out, int r, int cols) {
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < cols; ++j)
        out[i * cols + j] = m[key][static_cast<size_t>(i)][static_cast<size_t>(j)].get<double>();
  };
  mat("A", &b.A[0][0], 12, 12);
  mat("B", &b.B[0][0], 12, 4);
  mat("Q", &b.Q[0][0], 12, 12);
  mat("R", &b.R[0][0], 4, 4);
  mat("Pf", &b.Pf[0][0], 12, 12);
  b.umin = m["umin"].get<double>();
  b.umax = m["umax"].get<double>();
  for (int i = 0; i < 12; ++i) b.x0[i] = m["X0"][static_cast<size_t>(i)].get<double>();
  b.nh = c["knot_points"].get<int>();
  b.states = c["measured_states"].get<std::vector<std::vector<double>>>();
  b.u0_exact = c["u0_exact"].get<std::vector<std::vector<double>>>();
  b.U_exact = c["U_exact"].get<std::vector<std::vector<double>>>();
  b.ok = b.nh == nh && b.states.size() == 100 && b.u0_exact.size() == 100;
  return b;
}

/// The benchmark's model in a LinearMpc (horizon nh - 1, C = I, no state bounds).
template <typename Mpc>
bool load_quadrotor_model(const QuadrotorBenchmark& b, Mpc& mpc) {
  using T = typename Mpc::Scalar;
  if (!mpc.resize(12, 4, 12, b.nh - 1)) return false;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) {
      mpc.A(i, j) = T(b.A[i][j]);
      mpc.Q(i, j) = T(b.Q[i][j]);
      mpc.Pf(i, j) = T(b.Pf[i][j]);
    }
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 4; ++j) mpc.B(i, j) = T(b.B[i][j]);
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) mpc.R(i, j) = T(b.R[i][j]);
    mpc.u_lo(i) = T(b.umin);
    mpc.u_hi(i) = T(b.umax);
  }
  return true;
}

}  // namespace hqpctl::test
