#pragma once
// Test problems and independent references for core/mpc:
//  - LtiData: a linear MPC problem in plain Eigen (what the tests generate and load into the
//    fixed-size LinearMpc, and what the references read);
//  - riccati_reference: the finite-horizon LQR (Riccati recursion, long double);
//  - MsReference: the same MPC posed in multiple-shooting form (states and inputs as
//    variables, the dynamics as equality rows) and solved by core/qp, a second formulation
//    that shares no code with the condensing;
//  - kkt_unconstrained: the multiple-shooting KKT system solved by Eigen (long double), for
//    unconstrained problems with every feature (outputs, rate weight, M < P, references).
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "core/mpc/linear_mpc.h"
#include "core/qp/qp_solver.h"

namespace hqpctl::test {

using MatD = Eigen::MatrixXd;
using VecD = Eigen::VectorXd;
using MatL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using VecL = Eigen::Matrix<long double, Eigen::Dynamic, 1>;
constexpr double kInf = 1e20;

struct LtiData {
  int nx = 0, nu = 0, ny = 0, P = 1, M = 1;
  MatD A, B, C, Q, R, S, Pf;
  VecD c;
  VecD x_lo, x_hi, u_lo, u_hi, du_lo, du_hi;
  MatD y_ref;  // ny x P (column k - 1 for stage k = 1 .. P-1)
  VecD x_T;
  MatD u_ref;  // nu x M
  bool has_c = false, has_y_ref = false, has_x_T = false, has_u_ref = false;
  bool has_S = false;
  // Time-varying data (empty: the constant members above at every stage): A_k, B_k, c_k for
  // k = 0..P-1, input bounds of stage k = 0..P-1.
  std::vector<MatD> As, Bs;
  std::vector<VecD> cs, u_los, u_his;
  bool tv() const { return !As.empty(); }
  const MatD& Ak(int k) const { return As.empty() ? A : As[static_cast<size_t>(k)]; }
  const MatD& Bk(int k) const { return Bs.empty() ? B : Bs[static_cast<size_t>(k)]; }
  const VecD& ck(int k) const { return cs.empty() ? c : cs[static_cast<size_t>(k)]; }
  const VecD& ulo(int k) const { return u_los.empty() ? u_lo : u_los[static_cast<size_t>(k)]; }
  const VecD& uhi(int k) const { return u_his.empty() ? u_hi : u_his[static_cast<size_t>(k)]; }
};

/// Makes d time-varying: A_k, B_k, c_k perturbed per stage, input bounds per stage.
inline void make_time_varying(std::mt19937& g, LtiData& d, double spread) {
  std::normal_distribution<double> N(0, 1);
  d.As.clear();
  d.Bs.clear();
  d.cs.clear();
  d.u_los.clear();
  d.u_his.clear();
  for (int k = 0; k < d.P; ++k) {
    MatD A = d.A, B = d.B;
    for (int i = 0; i < d.nx; ++i) {
      for (int j = 0; j < d.nx; ++j) A(i, j) += spread * 0.3 * N(g);
      for (int j = 0; j < d.nu; ++j) B(i, j) += spread * N(g);
    }
    VecD c = VecD::Zero(d.nx);
    for (int i = 0; i < d.nx; ++i) c(i) = spread * 0.3 * N(g);
    d.As.push_back(A);
    d.Bs.push_back(B);
    d.cs.push_back(c);
    VecD lo = d.u_lo, hi = d.u_hi;
    for (int i = 0; i < d.nu; ++i) {
      const double shift = spread * 0.3 * N(g);
      if (lo(i) > -kInf) lo(i) += shift;
      if (hi(i) < kInf) hi(i) += shift;
      if (lo(i) > hi(i)) std::swap(lo(i), hi(i));
    }
    d.u_los.push_back(lo);
    d.u_his.push_back(hi);
  }
  d.has_c = true;
}

struct RandomLtiOptions {
  int nx = 3, nu = 2, ny = 3, P = 6, M = 0;  // M = 0: M = P
  bool outputs = false;                      // random C (ny x nx) instead of C = I
  bool rate_weight = false;                  // S
  bool affine = false;                       // c
  bool references = false;                   // y_ref, x_T, u_ref
  bool input_bounds = false;
  bool state_bounds = false;
  bool rate_bounds = false;
  double radius = 1.05;  // spectral radius of A (mildly unstable: the constraints matter)
};

inline MatD random_psd(std::mt19937& g, int n, double ridge) {
  std::normal_distribution<double> N(0, 1);
  MatD M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = N(g);
  MatD W = M.transpose() * M / n;
  W += ridge * MatD::Identity(n, n);
  return 0.5 * (W + W.transpose());
}

inline LtiData random_lti(std::mt19937& g, const RandomLtiOptions& o) {
  std::normal_distribution<double> N(0, 1);
  std::uniform_real_distribution<double> U(0, 1);
  LtiData d;
  d.nx = o.nx;
  d.nu = o.nu;
  d.ny = o.outputs ? o.ny : o.nx;
  d.P = o.P;
  d.M = o.M > 0 ? o.M : o.P;
  d.A = MatD(o.nx, o.nx);
  for (int i = 0; i < o.nx; ++i)
    for (int j = 0; j < o.nx; ++j) d.A(i, j) = N(g);
  const double rho = Eigen::EigenSolver<MatD>(d.A).eigenvalues().cwiseAbs().maxCoeff();
  d.A *= o.radius / rho;
  d.B = MatD(o.nx, o.nu);
  for (int i = 0; i < o.nx; ++i)
    for (int j = 0; j < o.nu; ++j) d.B(i, j) = N(g);
  if (o.outputs) {
    d.C = MatD(d.ny, o.nx);
    for (int i = 0; i < d.ny; ++i)
      for (int j = 0; j < o.nx; ++j) d.C(i, j) = N(g);
  } else {
    d.C = MatD::Identity(o.nx, o.nx);
  }
  d.Q = random_psd(g, d.ny, 0.1);
  d.R = random_psd(g, o.nu, 0.2);
  d.S = MatD::Zero(o.nu, o.nu);
  if (o.rate_weight) {
    d.S = random_psd(g, o.nu, 0.1);
    d.has_S = true;
  }
  d.Pf = random_psd(g, o.nx, 0.5) * 2.0;
  d.c = VecD::Zero(o.nx);
  if (o.affine) {
    for (int i = 0; i < o.nx; ++i) d.c(i) = 0.3 * N(g);
    d.has_c = true;
  }
  d.y_ref = MatD::Zero(d.ny, o.P);
  d.x_T = VecD::Zero(o.nx);
  d.u_ref = MatD::Zero(o.nu, d.M);
  if (o.references) {
    for (int k = 0; k < o.P; ++k)
      for (int i = 0; i < d.ny; ++i) d.y_ref(i, k) = N(g);
    for (int i = 0; i < o.nx; ++i) d.x_T(i) = N(g);
    for (int k = 0; k < d.M; ++k)
      for (int i = 0; i < o.nu; ++i) d.u_ref(i, k) = 0.3 * N(g);
    d.has_y_ref = d.has_x_T = d.has_u_ref = true;
  }
  d.x_lo = VecD::Constant(o.nx, -kInf);
  d.x_hi = VecD::Constant(o.nx, kInf);
  d.u_lo = VecD::Constant(o.nu, -kInf);
  d.u_hi = VecD::Constant(o.nu, kInf);
  d.du_lo = VecD::Constant(o.nu, -kInf);
  d.du_hi = VecD::Constant(o.nu, kInf);
  if (o.input_bounds)
    for (int i = 0; i < o.nu; ++i) {
      d.u_lo(i) = -0.3 - 0.5 * U(g);
      d.u_hi(i) = 0.3 + 0.5 * U(g);
      if (U(g) < 0.2) d.u_lo(i) = -kInf;  // some one-sided
    }
  if (o.state_bounds)
    for (int i = 0; i < o.nx; ++i) {
      if (U(g) < 0.3) continue;  // not every component bounded
      d.x_lo(i) = -1.0 - U(g);
      d.x_hi(i) = 1.0 + U(g);
      if (U(g) < 0.3) d.x_hi(i) = kInf;
    }
  if (o.rate_bounds)
    for (int i = 0; i < o.nu; ++i) {
      d.du_lo(i) = -0.2 - 0.3 * U(g);
      d.du_hi(i) = 0.2 + 0.3 * U(g);
    }
  return d;
}

/// Writes d into a LinearMpc (LTI accessors).
template <typename Mpc>
bool load(const LtiData& d, Mpc& mpc) {
  using T = typename Mpc::Scalar;
  if (!mpc.resize(d.nx, d.nu, d.ny, d.P, d.M)) return false;
  if (d.tv() && !Mpc::kTimeVarying) return false;
  if (Mpc::kTimeVarying) {  // per-stage storage: every stage (constant data repeated)
    for (int k = 0; k < d.P; ++k) {
      for (int i = 0; i < d.nx; ++i) {
        for (int j = 0; j < d.nx; ++j) mpc.A(k, i, j) = T(d.Ak(k)(i, j));
        for (int j = 0; j < d.nu; ++j) mpc.B(k, i, j) = T(d.Bk(k)(i, j));
        if (d.has_c) mpc.c(k, i) = T(d.ck(k)(i));
        mpc.x_lo(k + 1, i) = T(d.x_lo(i));
        mpc.x_hi(k + 1, i) = T(d.x_hi(i));
      }
      for (int i = 0; i < d.ny; ++i)
        for (int j = 0; j < d.nx; ++j) mpc.C(k, i, j) = T(d.C(i, j));
      for (int i = 0; i < d.nu; ++i) {
        mpc.u_lo(k, i) = T(d.ulo(k)(i));
        mpc.u_hi(k, i) = T(d.uhi(k)(i));
      }
    }
  }
  for (int i = 0; i < d.nx; ++i) {
    for (int j = 0; j < d.nx; ++j) {
      if (!Mpc::kTimeVarying) mpc.A(i, j) = T(d.A(i, j));
      mpc.Pf(i, j) = T(d.Pf(i, j));
    }
    if (!Mpc::kTimeVarying) {
      for (int j = 0; j < d.nu; ++j) mpc.B(i, j) = T(d.B(i, j));
      if (d.has_c) mpc.c(i) = T(d.c(i));
      mpc.x_lo(i) = T(d.x_lo(i));
      mpc.x_hi(i) = T(d.x_hi(i));
    }
  }
  for (int i = 0; i < d.ny; ++i) {
    if (!Mpc::kTimeVarying)
      for (int j = 0; j < d.nx; ++j) mpc.C(i, j) = T(d.C(i, j));
    for (int j = 0; j < d.ny; ++j) mpc.Q(i, j) = T(d.Q(i, j));
  }
  for (int i = 0; i < d.nu; ++i) {
    for (int j = 0; j < d.nu; ++j) {
      mpc.R(i, j) = T(d.R(i, j));
      mpc.S(i, j) = T(d.S(i, j));
    }
    if (!Mpc::kTimeVarying) {
      mpc.u_lo(i) = T(d.u_lo(i));
      mpc.u_hi(i) = T(d.u_hi(i));
    }
    mpc.du_lo(i) = T(d.du_lo(i));
    mpc.du_hi(i) = T(d.du_hi(i));
  }
  if (d.has_y_ref)
    for (int k = 1; k < d.P; ++k)
      for (int i = 0; i < d.ny; ++i) mpc.y_ref(k, i) = T(d.y_ref(i, k - 1));
  if (d.has_x_T)
    for (int i = 0; i < d.nx; ++i) mpc.x_T(i) = T(d.x_T(i));
  if (d.has_u_ref)
    for (int k = 0; k < d.M; ++k)
      for (int i = 0; i < d.nu; ++i) mpc.u_ref(k, i) = T(d.u_ref(i, k));
  return true;
}

/// Finite-horizon LQR by the Riccati recursion in long double: the optimal inputs u_0..u_{P-1}
/// (columns) of min sum_{k=1}^{P-1} 1/2 x'C'QCx + 1/2 x_P'Pf x_P + sum_k 1/2 u'Ru from x0,
/// and the optimal cost 1/2 x0'P_0 x0 in *cost.
inline MatD riccati_reference(const LtiData& d, const VecD& x0, double* cost) {
  const MatL A = d.A.cast<long double>(), B = d.B.cast<long double>();
  const MatL Qx = (d.C.transpose() * d.Q * d.C).cast<long double>();
  const MatL R = d.R.cast<long double>();
  std::vector<MatL> K(static_cast<size_t>(d.P));
  MatL P = d.Pf.cast<long double>();
  for (int k = d.P - 1; k >= 0; --k) {
    const MatL D = R + B.transpose() * P * B;
    K[static_cast<size_t>(k)] = D.ldlt().solve(B.transpose() * P * A);
    const MatL Qk = k >= 1 ? Qx : MatL::Zero(d.nx, d.nx);
    P = Qk + A.transpose() * P * A - (B.transpose() * P * A).transpose() * K[static_cast<size_t>(k)];
    P = (0.5L * (P + P.transpose())).eval();
  }
  VecL x = x0.cast<long double>();
  if (cost) {
    const VecL Px = P * x;
    long double c = 0;
    for (int i = 0; i < d.nx; ++i) c += x(i) * Px(i);
    *cost = static_cast<double>(0.5L * c);
  }
  MatD u(d.nu, d.P);
  for (int k = 0; k < d.P; ++k) {
    const VecL uk = -K[static_cast<size_t>(k)] * x;
    u.col(k) = uk.cast<double>();
    x = A * x + B * uk;
  }
  return u;
}

/// Index helpers of the multiple-shooting variables (x_1..x_P, u_0..u_{M-1}, slacks).
struct MsLayout {
  int nx, nu, P, M, ns;
  int x(int k, int i) const { return (k - 1) * nx + i; }     // k = 1..P
  int u(int k, int i) const { return P * nx + k * nu + i; }  // k = 0..M-1
  int s(int j) const { return P * nx + M * nu + j; }
  int n() const { return P * nx + M * nu + ns; }
};

/// The MPC cost of a multiple-shooting point (same definition as core/mpc's, for checks).
inline double ms_cost(const LtiData& d, const MsLayout& L, const VecD& z, const VecD& x0, const VecD& u_prev,
                      double slack_w, double slack_lin) {
  double J = 0;
  auto xk = [&](int k) { return k == 0 ? x0 : VecD(z.segment(L.x(k, 0), d.nx)); };
  auto uk = [&](int k) { return VecD(z.segment(L.u(std::min(k, d.M - 1), 0), d.nu)); };
  for (int k = 1; k < d.P; ++k) {
    const VecD e = d.C * xk(k) - (d.has_y_ref ? VecD(d.y_ref.col(k - 1)) : VecD::Zero(d.ny));
    J += 0.5 * e.dot(d.Q * e);
  }
  const VecD eT = xk(d.P) - (d.has_x_T ? d.x_T : VecD::Zero(d.nx));
  J += 0.5 * eT.dot(d.Pf * eT);
  for (int k = 0; k < d.M; ++k) {
    const VecD e = uk(k) - (d.has_u_ref ? VecD(d.u_ref.col(k)) : VecD::Zero(d.nu));
    J += 0.5 * e.dot(d.R * e);
    const VecD du = uk(k) - (k == 0 ? u_prev : uk(k - 1));
    J += 0.5 * du.dot(d.S * du);
  }
  for (int j = 0; j < L.ns; ++j) J += 0.5 * slack_w * z(L.s(j)) * z(L.s(j)) + slack_lin * z(L.s(j));
  return J;
}

/// The MPC as a multiple-shooting QP solved by core/qp (dense storage; small problems only).
class MsReference {
 public:
  static constexpr int kN = 96;
  static constexpr int kM = 240;
  struct Result {
    qp::Status status = qp::Status::kNotSolved;
    VecD z;
    MatD u;  // nu x P (held inputs repeated)
    double cost = 0;
    MsLayout layout{};
  };

  Result solve(const LtiData& d, const VecD& x0, const VecD& u_prev, bool soft, double slack_w, double slack_lin) {
    Result res;
    // slacks: one per state component with a finite bound
    std::vector<int> slack_of(static_cast<size_t>(d.nx), -1);
    int ns = 0;
    for (int j = 0; j < d.nx; ++j)
      if (soft && (d.x_lo(j) > -kInf || d.x_hi(j) < kInf)) slack_of[static_cast<size_t>(j)] = ns++;
    const MsLayout L{d.nx, d.nu, d.P, d.M, ns};
    res.layout = L;
    const int n = L.n();
    // rows: dynamics, input bounds, rate bounds, state bounds (2 when soft), slacks
    struct Row {
      std::vector<std::pair<int, double>> a;
      double lo, hi;
    };
    std::vector<Row> rows;
    for (int k = 0; k < d.P; ++k)
      for (int i = 0; i < d.nx; ++i) {  // x_{k+1} - A x_k - B u_k = c (+ A x0 at k = 0)
        Row r;
        r.a.push_back({L.x(k + 1, i), 1.0});
        double rhs = d.has_c ? d.ck(k)(i) : 0.0;
        for (int j = 0; j < d.nx; ++j) {
          if (k == 0)
            rhs += d.Ak(k)(i, j) * x0(j);
          else
            r.a.push_back({L.x(k, j), -d.Ak(k)(i, j)});
        }
        for (int j = 0; j < d.nu; ++j) r.a.push_back({L.u(std::min(k, d.M - 1), j), -d.Bk(k)(i, j)});
        r.lo = r.hi = rhs;
        rows.push_back(r);
      }
    for (int k = 0; k < (d.tv() ? d.P : d.M); ++k)  // held inputs meet each stage's bounds
      for (int i = 0; i < d.nu; ++i)
        if (d.ulo(k)(i) > -kInf || d.uhi(k)(i) < kInf)
          rows.push_back({{{L.u(std::min(k, d.M - 1), i), 1.0}}, d.ulo(k)(i), d.uhi(k)(i)});
    for (int k = 0; k < d.M; ++k)
      for (int i = 0; i < d.nu; ++i)
        if (d.du_lo(i) > -kInf || d.du_hi(i) < kInf) {
          Row r;
          r.a.push_back({L.u(k, i), 1.0});
          double off = 0;
          if (k > 0)
            r.a.push_back({L.u(k - 1, i), -1.0});
          else
            off = u_prev(i);
          r.lo = d.du_lo(i) > -kInf ? d.du_lo(i) + off : -kInf;
          r.hi = d.du_hi(i) < kInf ? d.du_hi(i) + off : kInf;
          rows.push_back(r);
        }
    for (int k = 1; k <= d.P; ++k)
      for (int j = 0; j < d.nx; ++j) {
        const bool lo = d.x_lo(j) > -kInf, hi = d.x_hi(j) < kInf;
        if (!lo && !hi) continue;
        const int s = slack_of[static_cast<size_t>(j)];
        if (s < 0) {
          rows.push_back({{{L.x(k, j), 1.0}}, d.x_lo(j), d.x_hi(j)});
          continue;
        }
        if (lo) rows.push_back({{{L.x(k, j), 1.0}, {L.s(s), 1.0}}, d.x_lo(j), kInf});
        if (hi) rows.push_back({{{L.x(k, j), 1.0}, {L.s(s), -1.0}}, -kInf, d.x_hi(j)});
      }
    for (int j = 0; j < ns; ++j) rows.push_back({{{L.s(j), 1.0}}, 0.0, kInf});
    const int m = static_cast<int>(rows.size());
    if (n > kN || m > kM) return res;
    prob_->resize(n, m);
    // cost
    MatD H = MatD::Zero(n, n);
    VecD q = VecD::Zero(n);
    const MatD CQC = d.C.transpose() * d.Q * d.C;
    for (int k = 1; k < d.P; ++k) {
      H.block(L.x(k, 0), L.x(k, 0), d.nx, d.nx) += CQC;
      if (d.has_y_ref) q.segment(L.x(k, 0), d.nx) -= d.C.transpose() * d.Q * d.y_ref.col(k - 1);
    }
    H.block(L.x(d.P, 0), L.x(d.P, 0), d.nx, d.nx) += d.Pf;
    if (d.has_x_T) q.segment(L.x(d.P, 0), d.nx) -= d.Pf * d.x_T;
    for (int k = 0; k < d.M; ++k) {
      H.block(L.u(k, 0), L.u(k, 0), d.nu, d.nu) += d.R + d.S;
      if (d.has_u_ref) q.segment(L.u(k, 0), d.nu) -= d.R * d.u_ref.col(k);
      if (k > 0) {
        H.block(L.u(k - 1, 0), L.u(k - 1, 0), d.nu, d.nu) += d.S;
        H.block(L.u(k, 0), L.u(k - 1, 0), d.nu, d.nu) -= d.S;
        H.block(L.u(k - 1, 0), L.u(k, 0), d.nu, d.nu) -= d.S;
      } else {
        q.segment(L.u(0, 0), d.nu) -= d.S * u_prev;
      }
    }
    for (int j = 0; j < ns; ++j) {
      H(L.s(j), L.s(j)) = slack_w;
      q(L.s(j)) = slack_lin;
    }
    for (int i = 0; i < n; ++i) {
      prob_->q(i) = q(i);
      for (int j = 0; j < n; ++j) prob_->P(i, j) = H(i, j);
    }
    for (int r = 0; r < m; ++r) {
      for (const auto& e : rows[static_cast<size_t>(r)].a) prob_->A(r, e.first) += e.second;
      prob_->l(r) = rows[static_cast<size_t>(r)].lo;
      prob_->u(r) = rows[static_cast<size_t>(r)].hi;
    }
    solver_->reset();
    res.status = solver_->solve(*prob_);
    res.z = VecD(n);
    for (int i = 0; i < n; ++i) res.z(i) = solver_->x()[i];
    res.u = MatD(d.nu, d.P);
    for (int k = 0; k < d.P; ++k) res.u.col(k) = res.z.segment(L.u(std::min(k, d.M - 1), 0), d.nu);
    res.cost = ms_cost(d, L, res.z, x0, u_prev, slack_w, slack_lin);
    return res;
  }

 private:
  std::unique_ptr<qp::Problem<double, kN, kM>> prob_ = std::make_unique<qp::Problem<double, kN, kM>>();
  std::unique_ptr<qp::Solver<double, kN, kM>> solver_ = std::make_unique<qp::Solver<double, kN, kM>>();
};

/// Unconstrained MPC by the KKT system of its multiple-shooting form, long double (every
/// feature: outputs, rate weight, M < P, affine term, references). Returns inputs (nu x P).
inline MatD kkt_unconstrained(const LtiData& d, const VecD& x0, const VecD& u_prev, double* cost) {
  LtiData e = d;
  e.x_lo.setConstant(-kInf);
  e.x_hi.setConstant(kInf);
  e.u_lo.setConstant(-kInf);
  e.u_hi.setConstant(kInf);
  e.du_lo.setConstant(-kInf);
  e.du_hi.setConstant(kInf);
  const MsLayout L{d.nx, d.nu, d.P, d.M, 0};
  const int n = L.n();
  const int me = d.P * d.nx;
  MatL K = MatL::Zero(n + me, n + me);
  VecL rhs = VecL::Zero(n + me);
  const MatD CQC = d.C.transpose() * d.Q * d.C;
  for (int k = 1; k < d.P; ++k) {
    K.block(L.x(k, 0), L.x(k, 0), d.nx, d.nx) += CQC.cast<long double>();
    if (d.has_y_ref) rhs.segment(L.x(k, 0), d.nx) += (d.C.transpose() * d.Q * d.y_ref.col(k - 1)).cast<long double>();
  }
  K.block(L.x(d.P, 0), L.x(d.P, 0), d.nx, d.nx) += d.Pf.cast<long double>();
  if (d.has_x_T) rhs.segment(L.x(d.P, 0), d.nx) += (d.Pf * d.x_T).cast<long double>();
  for (int k = 0; k < d.M; ++k) {
    K.block(L.u(k, 0), L.u(k, 0), d.nu, d.nu) += (d.R + d.S).cast<long double>();
    if (d.has_u_ref) rhs.segment(L.u(k, 0), d.nu) += (d.R * d.u_ref.col(k)).cast<long double>();
    if (k > 0) {
      K.block(L.u(k - 1, 0), L.u(k - 1, 0), d.nu, d.nu) += d.S.cast<long double>();
      K.block(L.u(k, 0), L.u(k - 1, 0), d.nu, d.nu) -= d.S.cast<long double>();
      K.block(L.u(k - 1, 0), L.u(k, 0), d.nu, d.nu) -= d.S.cast<long double>();
    } else {
      rhs.segment(L.u(0, 0), d.nu) += (d.S * u_prev).cast<long double>();
    }
  }
  for (int k = 0; k < d.P; ++k)
    for (int i = 0; i < d.nx; ++i) {
      const int r = n + k * d.nx + i;
      K(r, L.x(k + 1, i)) = 1;
      long double b = d.has_c ? d.ck(k)(i) : 0.0;
      for (int j = 0; j < d.nx; ++j) {
        if (k == 0)
          b += d.Ak(k)(i, j) * x0(j);
        else
          K(r, L.x(k, j)) = -d.Ak(k)(i, j);
      }
      for (int j = 0; j < d.nu; ++j) K(r, L.u(std::min(k, d.M - 1), j)) += -d.Bk(k)(i, j);
      rhs(r) = b;
    }
  for (int r = n; r < n + me; ++r)
    for (int c = 0; c < n; ++c) K(c, r) = K(r, c);
  const VecL sol = K.fullPivLu().solve(rhs);
  const VecD z = sol.head(n).cast<double>();
  if (cost) *cost = ms_cost(d, L, z, x0, u_prev, 0, 0);
  MatD u(d.nu, d.P);
  for (int k = 0; k < d.P; ++k) u.col(k) = z.segment(L.u(std::min(k, d.M - 1), 0), d.nu);
  return u;
}

inline double max_abs_diff(const MatD& a, const MatD& b) { return (a - b).cwiseAbs().maxCoeff(); }

}  // namespace hqpctl::test
