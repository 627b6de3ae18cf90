#pragma once
// Checks of core/model against MuJoCo (the oracle), written once for any robot and scalar.
// Each check runs kStates random states and returns the worst relative error it saw.
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "alloc_counter.h"
#include "core/model/centroidal.h"
#include "core/model/dynamics.h"
#include "core/model/kinematics.h"
#include "mujoco_oracle.h"

// CppUTest last: its new/malloc macros must not see the standard or Eigen headers.
#include <CppUTest/TestHarness.h>

namespace hqpctl::test {

constexpr int kStates = 200;

/// Tolerance per scalar: 1e-9 relative in double, 1e-4 in float (core/model/README.md).
template <class T>
constexpr double tolerance() {
  return sizeof(T) == sizeof(double) ? 1e-9 : 1e-4;
}

template <class T, class Robot>
struct ModelFixture {
  using Q = Eigen::Matrix<T, Robot::kNq, 1>;
  using V = Eigen::Matrix<T, Robot::kNv, 1>;
  static constexpr int nv = Robot::kNv;
  static constexpr int nq = Robot::kNq;

  explicit ModelFixture(const char* xml, unsigned seed) : mj(xml), rng(seed) {}

  /// Next random state, rounded to T so both sides see the same numbers.
  void next(double vmax = 2.0) {
    mj.random_state(rng, vmax, qd, vd);
    for (int i = 0; i < nq; ++i) {
      q[i] = static_cast<T>(qd[i]);
      qd[i] = static_cast<double>(q[i]);
    }
    for (int i = 0; i < nv; ++i) {
      v[i] = static_cast<T>(vd[i]);
      vd[i] = static_cast<double>(v[i]);
    }
  }

  template <class Mat>
  static std::vector<double> to_row_major(const Mat& A) {
    std::vector<double> r(A.rows() * A.cols());
    for (int i = 0; i < A.rows(); ++i)
      for (int j = 0; j < A.cols(); ++j) r[i * A.cols() + j] = static_cast<double>(A(i, j));
    return r;
  }

  MjOracle mj;
  std::mt19937 rng;
  model::Model<T, Robot> model;
  model::Data<T, Robot> data;
  Q q;
  V v;
  std::vector<double> qd, vd;
};

inline void report(const char* what, double worst, double tol) {
  std::printf("  %-34s worst rel. error %.3g (tol %.0e)\n", what, worst, tol);
  if (!(worst <= tol)) FAIL(what);
}

template <class T, class Robot>
void check_mass_matrix(const char* xml, const char* label) {
  auto* f = new ModelFixture<T, Robot>(xml, 1);
  CHECK(f->mj.ok());
  double worst = 0;
  for (int s = 0; s < kStates; ++s) {
    f->next();
    f->mj.forward(f->qd, f->vd);
    const auto Mmj = f->mj.full_mass_matrix();
    LONGS_EQUAL(0, (int)model::forward_kinematics(f->model, f->data, f->q));
    LONGS_EQUAL(0, (int)model::crba(f->model, f->data));
    const auto Mme = f->to_row_major(f->data.M);
    worst = std::fmax(worst, rel_error(Mme.data(), Mmj.data(), (int)Mmj.size()));
  }
  report(label, worst, tolerance<T>());
  delete f;
}

template <class T, class Robot>
void check_bias_and_gravity(const char* xml, const char* label) {
  auto* f = new ModelFixture<T, Robot>(xml, 2);
  double worst_h = 0, worst_g = 0;
  const std::vector<double> zero(Robot::kNv, 0.0);
  for (int s = 0; s < kStates; ++s) {
    f->next();
    f->mj.forward(f->qd, f->vd);
    const auto h = f->mj.bias();
    f->mj.forward(f->qd, zero);
    const auto g = f->mj.bias();
    LONGS_EQUAL(0, (int)model::forward_kinematics(f->model, f->data, f->q, f->v));
    LONGS_EQUAL(0, (int)model::nonlinear_effects(f->model, f->data));
    LONGS_EQUAL(0, (int)model::gravity(f->model, f->data));
    const auto hm = f->to_row_major(f->data.h);
    const auto gm = f->to_row_major(f->data.g);
    worst_h = std::fmax(worst_h, rel_error(hm.data(), h.data(), Robot::kNv));
    worst_g = std::fmax(worst_g, rel_error(gm.data(), g.data(), Robot::kNv));
  }
  std::string l(label);
  report((l + " h = qfrc_bias").c_str(), worst_h, tolerance<T>());
  report((l + " g = qfrc_bias(v=0)").c_str(), worst_g, tolerance<T>());
  delete f;
}

/// World-aligned and local frame Jacobians of every frame vs mj_jacSite.
template <class T, class Robot>
void check_frame_jacobians(const char* xml, const char* label) {
  auto* f = new ModelFixture<T, Robot>(xml, 3);
  double worst_w = 0, worst_l = 0, worst_v = 0, worst_p = 0;
  Eigen::Matrix<T, 6, Robot::kNv> J;
  for (int s = 0; s < kStates; ++s) {
    f->next();
    f->mj.forward(f->qd, f->vd);
    LONGS_EQUAL(0, (int)model::forward_kinematics(f->model, f->data, f->q, f->v));
    for (int fr = 0; fr < Robot::kNumFrames; ++fr) {
      // Placement vs site_xpos / site_xmat (row-major R), as one 12-vector [p; R].
      model::Transform<T> X;
      LONGS_EQUAL(0, (int)model::frame_placement(f->model, f->data, fr, X));
      double pm[12], pr[12];
      for (int k = 0; k < 3; ++k) {
        pm[k] = (double)X.p[k];
        pr[k] = f->mj.d()->site_xpos[3 * fr + k];
      }
      for (int k = 0; k < 9; ++k) {
        pm[3 + k] = (double)X.R(k / 3, k % 3);
        pr[3 + k] = f->mj.d()->site_xmat[9 * fr + k];
      }
      worst_p = std::fmax(worst_p, rel_error(pm, pr, 12));
      const auto Jmj = f->mj.site_jacobian(fr);
      LONGS_EQUAL(0, (int)model::frame_jacobian(f->model, f->data, fr, model::Ref::kWorldAligned, J));
      auto Jme = f->to_row_major(J);
      worst_w = std::fmax(worst_w, rel_error(Jme.data(), Jmj.data(), 6 * Robot::kNv));
      // Local: rotate MuJoCo's rows into the site axes (site_xmat, row-major R).
      const double* R = f->mj.d()->site_xmat + 9 * fr;
      std::vector<double> Jl(6 * Robot::kNv);
      for (int c = 0; c < Robot::kNv; ++c)
        for (int blk = 0; blk < 2; ++blk)
          for (int r = 0; r < 3; ++r) {
            double acc = 0;
            for (int k = 0; k < 3; ++k) acc += R[3 * k + r] * Jmj[(3 * blk + k) * Robot::kNv + c];
            Jl[(3 * blk + r) * Robot::kNv + c] = acc;
          }
      LONGS_EQUAL(0, (int)model::frame_jacobian(f->model, f->data, fr, model::Ref::kLocal, J));
      Jme = f->to_row_major(J);
      worst_l = std::fmax(worst_l, rel_error(Jme.data(), Jl.data(), 6 * Robot::kNv));
      // Frame velocity = J v (MuJoCo's J times v).
      model::Motion<T> vel;
      LONGS_EQUAL(0, (int)model::frame_velocity(f->model, f->data, fr, model::Ref::kWorldAligned, vel));
      double vm[6] = {0, 0, 0, 0, 0, 0}, vme[6];
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < Robot::kNv; ++c) vm[r] += Jmj[r * Robot::kNv + c] * f->vd[c];
      for (int r = 0; r < 3; ++r) {
        vme[r] = (double)vel.lin[r];
        vme[3 + r] = (double)vel.ang[r];
      }
      worst_v = std::fmax(worst_v, rel_error(vme, vm, 6));
    }
  }
  std::string l(label);
  report((l + " frame placement").c_str(), worst_p, tolerance<T>());
  report((l + " J world-aligned").c_str(), worst_w, tolerance<T>());
  report((l + " J local").c_str(), worst_l, tolerance<T>());
  report((l + " frame velocity").c_str(), worst_v, tolerance<T>());
  delete f;
}

/// J̇v of every frame: (a) against MuJoCo's site acceleration at qacc = 0 (exact oracle),
/// (b) against a central finite difference of (J v) along the motion (MuJoCo's J), looser
/// tolerance because a difference quotient is only accurate to ~1e-7 here.
template <class T, class Robot>
void check_frame_bias_acceleration(const char* xml, const char* label, bool with_fd) {
  auto* f = new ModelFixture<T, Robot>(xml, 4);
  double worst_w = 0, worst_l = 0, worst_fd = 0;
  const int nv = Robot::kNv;
  for (int s = 0; s < kStates; ++s) {
    f->next();
    // J̇v can be exactly zero (e.g. the base origin at constant world velocity) while each of
    // its terms is ~|v|^2 x 1 m: relative to max(|reference|, |v|_inf^2 x 1 m), otherwise a
    // float's rounding of a cancelled term would count as an infinite relative error.
    double vinf = 0;
    for (double x : f->vd) vinf = std::fmax(vinf, std::fabs(x));
    const double floor = vinf * vinf;
    LONGS_EQUAL(0, (int)model::forward_kinematics(f->model, f->data, f->q, f->v));
    for (int fr = 0; fr < Robot::kNumFrames; ++fr) {
      const auto amj = f->mj.site_bias_acceleration(f->qd, f->vd, fr);
      model::Motion<T> a, vl;
      LONGS_EQUAL(0, (int)model::frame_bias_acceleration(f->model, f->data, fr, model::Ref::kWorldAligned, a));
      double am[6];
      for (int r = 0; r < 3; ++r) {
        am[r] = (double)a.lin[r];
        am[3 + r] = (double)a.ang[r];
      }
      worst_w = std::fmax(worst_w, rel_error(am, amj.data(), 6, floor));
      // Local: lin = R^T p'' - w_l x v_l, ang = R^T w' (d/dt of the local twist).
      LONGS_EQUAL(0, (int)model::frame_bias_acceleration(f->model, f->data, fr, model::Ref::kLocal, a));
      LONGS_EQUAL(0, (int)model::frame_velocity(f->model, f->data, fr, model::Ref::kLocal, vl));
      const double* R = f->mj.d()->site_xmat + 9 * fr;
      Eigen::Vector3d pl, wl, vlin, wang;
      for (int r = 0; r < 3; ++r) {
        pl[r] = R[r] * amj[0] + R[3 + r] * amj[1] + R[6 + r] * amj[2];
        wl[r] = R[r] * amj[3] + R[3 + r] * amj[4] + R[6 + r] * amj[5];
        vlin[r] = (double)vl.lin[r];
        wang[r] = (double)vl.ang[r];
      }
      const Eigen::Vector3d ll = pl - wang.cross(vlin);
      const double ref[6] = {ll[0], ll[1], ll[2], wl[0], wl[1], wl[2]};
      for (int r = 0; r < 3; ++r) {
        am[r] = (double)a.lin[r];
        am[3 + r] = (double)a.ang[r];
      }
      worst_l = std::fmax(worst_l, rel_error(am, ref, 6, floor));
    }
    if (!with_fd) continue;
    // Finite difference of J(q(t)) v along q(t) = q + t v (MuJoCo's integrator and Jacobian).
    const double eps = 1e-5;
    std::vector<double> qp = f->qd, qm = f->qd;
    mj_integratePos(f->mj.m(), qp.data(), f->vd.data(), eps);
    mj_integratePos(f->mj.m(), qm.data(), f->vd.data(), -eps);
    for (int fr = 0; fr < Robot::kNumFrames; ++fr) {
      f->mj.forward(qp, f->vd);
      const auto Jp = f->mj.site_jacobian(fr);
      f->mj.forward(qm, f->vd);
      const auto Jm = f->mj.site_jacobian(fr);
      double fd[6] = {0, 0, 0, 0, 0, 0};
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < nv; ++c) fd[r] += (Jp[r * nv + c] - Jm[r * nv + c]) * f->vd[c] / (2 * eps);
      model::Motion<T> a;
      LONGS_EQUAL(0, (int)model::frame_bias_acceleration(f->model, f->data, fr, model::Ref::kWorldAligned, a));
      double am[6];
      for (int r = 0; r < 3; ++r) {
        am[r] = (double)a.lin[r];
        am[3 + r] = (double)a.ang[r];
      }
      worst_fd = std::fmax(worst_fd, rel_error(am, fd, 6, floor));
    }
  }
  std::string l(label);
  report((l + " Jdot v world-aligned").c_str(), worst_w, tolerance<T>());
  report((l + " Jdot v local").c_str(), worst_l, tolerance<T>());
  if (with_fd) report((l + " Jdot v vs finite diff (1e-6)").c_str(), worst_fd, std::fmax(1e-6, tolerance<T>()));
  delete f;
}

template <class T, class Robot>
void check_centroidal(const char* xml, const char* label) {
  auto* f = new ModelFixture<T, Robot>(xml, 5);
  double worst_c = 0, worst_j = 0, worst_a = 0;
  const int nv = Robot::kNv;
  std::vector<double> jp(3 * nv);
  for (int s = 0; s < kStates; ++s) {
    f->next();
    f->mj.forward(f->qd, f->vd);
    LONGS_EQUAL(0, (int)model::forward_kinematics(f->model, f->data, f->q));
    LONGS_EQUAL(0, (int)model::centroidal_map(f->model, f->data));
    const double* G = f->mj.d()->subtree_com + 3 * f->mj.m()->body_rootid[1];
    double c[3] = {(double)f->data.com[0], (double)f->data.com[1], (double)f->data.com[2]};
    worst_c = std::fmax(worst_c, rel_error(c, G, 3));
    mj_jacSubtreeCom(f->mj.m(), f->mj.d(), jp.data(), f->mj.m()->body_rootid[1]);
    const auto Jme = f->to_row_major(f->data.Jcom);
    worst_j = std::fmax(worst_j, rel_error(Jme.data(), jp.data(), 3 * nv));
    const auto A = f->mj.centroidal_matrix();
    const auto Ame = f->to_row_major(f->data.Ag);
    worst_a = std::fmax(worst_a, rel_error(Ame.data(), A.data(), 6 * nv));
  }
  // Centroidal bias Ȧg v vs MuJoCo's body accelerations (denominator floor as for J̇v).
  double worst_b = 0;
  for (int s = 0; s < kStates; ++s) {
    f->next();
    double vinf = 0;
    for (double x : f->vd) vinf = std::fmax(vinf, std::fabs(x));
    const auto ref = f->mj.centroidal_bias(f->qd, f->vd);
    LONGS_EQUAL(0, (int)model::forward_kinematics(f->model, f->data, f->q, f->v));
    model::Vec6<T> b;
    LONGS_EQUAL(0, (int)model::centroidal_bias(f->model, f->data, b));
    double bm[6];
    for (int k = 0; k < 6; ++k) bm[k] = (double)b[k];
    worst_b = std::fmax(worst_b, rel_error(bm, ref.data(), 6, vinf * vinf * Robot::kMass));
  }
  std::string l(label);
  report((l + " centroidal bias Agdot v").c_str(), worst_b, tolerance<T>());
  report((l + " CoM").c_str(), worst_c, tolerance<T>());
  report((l + " CoM Jacobian").c_str(), worst_j, tolerance<T>());
  report((l + " centroidal momentum matrix").c_str(), worst_a, tolerance<T>());
  delete f;
}

/// ABA vs MuJoCo's qacc (M^-1 (tau - bias), contacts/limits/passive off) and vs our own
/// M^-1 (tau - h). Relative error on qdd is bounded by cond(M) * eps, so the tolerance is
/// tolerance() times 10 (cond(M) reaches ~1e4 with the light armatures).
template <class T, class Robot>
void check_aba(const char* xml, const char* label) {
  auto* f = new ModelFixture<T, Robot>(xml, 6);
  double worst_mj = 0, worst_self = 0;
  const int nv = Robot::kNv;
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  Eigen::Matrix<T, Robot::kNv, 1> tau;
  std::vector<double> taud(nv);
  for (int s = 0; s < kStates; ++s) {
    f->next();
    for (int i = 0; i < nv; ++i) {
      tau[i] = static_cast<T>(u(f->rng));
      taud[i] = (double)tau[i];
    }
    const auto qacc = f->mj.forward_dynamics(f->qd, f->vd, taud);
    LONGS_EQUAL(0, (int)model::forward_kinematics(f->model, f->data, f->q, f->v));
    LONGS_EQUAL(0, (int)model::aba(f->model, f->data, tau));
    const auto qdd = f->to_row_major(f->data.qdd);
    worst_mj = std::fmax(worst_mj, rel_error(qdd.data(), qacc.data(), nv));
    LONGS_EQUAL(0, (int)model::crba(f->model, f->data));
    LONGS_EQUAL(0, (int)model::nonlinear_effects(f->model, f->data));
    const Eigen::Matrix<double, Robot::kNv, 1> ref =
        f->data.M.template cast<double>().ldlt().solve((tau - f->data.h).template cast<double>());
    worst_self = std::fmax(worst_self, rel_error(qdd.data(), ref.data(), nv));
  }
  std::string l(label);
  report((l + " ABA vs MuJoCo qacc").c_str(), worst_mj, 10 * tolerance<T>());
  report((l + " ABA vs M^-1(tau - h)").c_str(), worst_self, 10 * tolerance<T>());
  delete f;
}

/// Every algorithm, run after warm-up, makes zero heap allocations.
template <class T, class Robot>
void check_no_allocations(const char* xml) {
  auto* f = new ModelFixture<T, Robot>(xml, 7);
  f->next();
  Eigen::Matrix<T, 6, Robot::kNv> J;
  model::Motion<T> a;
  model::Transform<T> X;
  const Eigen::Matrix<T, Robot::kNv, 1> tau = Eigen::Matrix<T, Robot::kNv, 1>::Zero();
  CHECK(heap_counting_active());
  AllocationCounter counter;
  int bad = 0;
  bad += model::forward_kinematics(f->model, f->data, f->q) != model::Status::kOk;
  bad += model::forward_kinematics(f->model, f->data, f->q, f->v) != model::Status::kOk;
  bad += model::crba(f->model, f->data) != model::Status::kOk;
  bad += model::nonlinear_effects(f->model, f->data) != model::Status::kOk;
  bad += model::gravity(f->model, f->data) != model::Status::kOk;
  bad += model::center_of_mass(f->model, f->data) != model::Status::kOk;
  bad += model::centroidal_map(f->model, f->data) != model::Status::kOk;
  model::Vec6<T> cb;
  bad += model::centroidal_bias(f->model, f->data, cb) != model::Status::kOk;
  for (int fr = 0; fr < Robot::kNumFrames; ++fr) {
    bad += model::frame_placement(f->model, f->data, fr, X) != model::Status::kOk;
    bad += model::frame_jacobian(f->model, f->data, fr, model::Ref::kLocal, J) != model::Status::kOk;
    bad += model::frame_jacobian(f->model, f->data, fr, model::Ref::kWorldAligned, J) != model::Status::kOk;
    bad += model::frame_velocity(f->model, f->data, fr, model::Ref::kLocal, a) != model::Status::kOk;
    bad += model::frame_bias_acceleration(f->model, f->data, fr, model::Ref::kWorldAligned, a) != model::Status::kOk;
  }
  bad += model::aba(f->model, f->data, tau) != model::Status::kOk;
  const auto n = counter.allocations();
  LONGS_EQUAL(0, bad);
  LONGS_EQUAL(0, n);
  delete f;
}

}  // namespace hqpctl::test
