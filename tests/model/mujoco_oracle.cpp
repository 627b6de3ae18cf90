#include "mujoco_oracle.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

// Last: CppUTest's macros must not see the standard headers.
#include <CppUTest/TestHarness.h>
#include <CppUTest/MemoryLeakWarningPlugin.h>

namespace hqpctl::test {

namespace {
void mj_error(const char* msg) {
  std::fprintf(stderr, "MuJoCo error: %s\n", msg);
  std::abort();
}
}  // namespace

MjOracle::MjOracle(const char* xml_path) {
  mju_user_error = mj_error;
  char err[1024] = {0};
  // MuJoCo 2.2.2's XML compiler keeps some allocations alive after mj_loadXML (caches inside
  // libmujoco): not ours to fix, so CppUTest's leak detector does not watch the load.
  MemoryLeakWarningPlugin::saveAndDisableNewDeleteOverloads();
  m_ = mj_loadXML(xml_path, nullptr, err, sizeof err);
  MemoryLeakWarningPlugin::restoreNewDeleteOverloads();
  if (!m_) {
    std::fprintf(stderr, "cannot load %s: %s\n", xml_path, err);
    return;
  }
  m_->opt.disableflags |= mjDSBL_CONTACT | mjDSBL_LIMIT | mjDSBL_PASSIVE | mjDSBL_EQUALITY | mjDSBL_FRICTIONLOSS;
  d_ = mj_makeData(m_);
}

MjOracle::~MjOracle() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

void MjOracle::random_state(std::mt19937& rng, double vmax, std::vector<double>& q, std::vector<double>& v) const {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  q.assign(m_->nq, 0.0);
  v.assign(m_->nv, 0.0);
  for (int j = 0; j < m_->njnt; ++j) {
    double* qq = q.data() + m_->jnt_qposadr[j];
    switch (m_->jnt_type[j]) {
      case mjJNT_FREE: {
        for (int i = 0; i < 3; ++i) qq[i] = u(rng);
        double s = 0;
        for (int i = 3; i < 7; ++i) {
          qq[i] = n01(rng);
          s += qq[i] * qq[i];
        }
        for (int i = 3; i < 7; ++i) qq[i] /= std::sqrt(s);
        break;
      }
      case mjJNT_HINGE:
      case mjJNT_SLIDE: {
        double lo = -M_PI, hi = M_PI;
        if (m_->jnt_limited[j]) {
          lo = m_->jnt_range[2 * j];
          hi = m_->jnt_range[2 * j + 1];
        }
        qq[0] = lo + (hi - lo) * 0.5 * (u(rng) + 1.0);
        break;
      }
      default:
        break;
    }
  }
  for (int i = 0; i < m_->nv; ++i) v[i] = vmax * u(rng);
}

void MjOracle::forward(const std::vector<double>& q, const std::vector<double>& v) {
  std::memcpy(d_->qpos, q.data(), sizeof(double) * m_->nq);
  std::memcpy(d_->qvel, v.data(), sizeof(double) * m_->nv);
  mju_zero(d_->qfrc_applied, m_->nv);
  mju_zero(d_->ctrl, m_->nu);
  mj_forward(m_, d_);
}

std::vector<double> MjOracle::full_mass_matrix() const {
  std::vector<double> M(m_->nv * m_->nv);
  mj_fullM(m_, M.data(), d_->qM);
  return M;
}

std::vector<double> MjOracle::bias() const { return std::vector<double>(d_->qfrc_bias, d_->qfrc_bias + m_->nv); }

std::vector<double> MjOracle::site_jacobian(int site) const {
  std::vector<double> J(6 * m_->nv);
  mj_jacSite(m_, d_, J.data(), J.data() + 3 * m_->nv, site);
  return J;
}

std::vector<double> MjOracle::site_bias_acceleration(const std::vector<double>& q, const std::vector<double>& v,
                                                     int site) {
  mjtNum g[3];
  mju_copy3(g, m_->opt.gravity);
  mju_zero3(m_->opt.gravity);
  forward(q, v);
  mju_zero(d_->qacc, m_->nv);
  mj_rnePostConstraint(m_, d_);
  mjtNum res[6];
  mj_objectAcceleration(m_, d_, mjOBJ_SITE, site, res, 0);
  mju_copy3(m_->opt.gravity, g);
  return {res[3], res[4], res[5], res[0], res[1], res[2]};
}

std::vector<double> MjOracle::centroidal_bias(const std::vector<double>& q, const std::vector<double>& v) {
  mjtNum g[3];
  mju_copy3(g, m_->opt.gravity);
  mju_zero3(m_->opt.gravity);
  forward(q, v);
  mju_zero(d_->qacc, m_->nv);
  mj_rnePostConstraint(m_, d_);
  std::vector<double> out(6, 0.0);
  const double* G = d_->subtree_com + 3 * m_->body_rootid[1];
  for (int b = 1; b < m_->nbody; ++b) {
    mjtNum vel[6], acc[6];
    mj_objectVelocity(m_, d_, mjOBJ_BODY, b, vel, 0);      // [w; v] at the body com, world axes
    mj_objectAcceleration(m_, d_, mjOBJ_BODY, b, acc, 0);  // [w'; c''] at the body com
    const double mb = m_->body_mass[b];
    const double* R = d_->ximat + 9 * b;
    const double* I = m_->body_inertia + 3 * b;
    double Iw[9];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        double s = 0;
        for (int k = 0; k < 3; ++k) s += R[3 * r + k] * I[k] * R[3 * c + k];
        Iw[3 * r + c] = s;
      }
    double Iwdot[3], Iww[3];
    for (int r = 0; r < 3; ++r) {
      Iwdot[r] = Iw[3 * r] * acc[0] + Iw[3 * r + 1] * acc[1] + Iw[3 * r + 2] * acc[2];
      Iww[r] = Iw[3 * r] * vel[0] + Iw[3 * r + 1] * vel[1] + Iw[3 * r + 2] * vel[2];
    }
    double wxIw[3], rxa[3];
    mju_cross(wxIw, vel, Iww);
    const double rr[3] = {d_->xipos[3 * b] - G[0], d_->xipos[3 * b + 1] - G[1], d_->xipos[3 * b + 2] - G[2]};
    mju_cross(rxa, rr, acc + 3);
    for (int k = 0; k < 3; ++k) {
      out[k] += mb * acc[3 + k];
      out[3 + k] += Iwdot[k] + wxIw[k] + mb * rxa[k];
    }
  }
  mju_copy3(m_->opt.gravity, g);
  return out;
}

std::vector<double> MjOracle::centroidal_matrix() const {
  const int nv = m_->nv;
  std::vector<double> A(6 * nv, 0.0), jp(3 * nv), jr(3 * nv);
  const double* G = d_->subtree_com + 3 * m_->body_rootid[1];
  for (int b = 1; b < m_->nbody; ++b) {
    const double mb = m_->body_mass[b];
    mj_jacBodyCom(m_, d_, jp.data(), jr.data(), b);
    // world inertia about the body com: R diag(I) R^T with R = ximat
    const double* R = d_->ximat + 9 * b;
    const double* I = m_->body_inertia + 3 * b;
    double Iw[9];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        double s = 0;
        for (int k = 0; k < 3; ++k) s += R[3 * r + k] * I[k] * R[3 * c + k];
        Iw[3 * r + c] = s;
      }
    const double* cb = d_->xipos + 3 * b;
    const double r[3] = {cb[0] - G[0], cb[1] - G[1], cb[2] - G[2]};
    for (int col = 0; col < nv; ++col) {
      const double p[3] = {jp[col], jp[nv + col], jp[2 * nv + col]};
      const double w[3] = {jr[col], jr[nv + col], jr[2 * nv + col]};
      for (int k = 0; k < 3; ++k) A[k * nv + col] += mb * p[k];
      const double cr[3] = {r[1] * p[2] - r[2] * p[1], r[2] * p[0] - r[0] * p[2], r[0] * p[1] - r[1] * p[0]};
      for (int k = 0; k < 3; ++k)
        A[(3 + k) * nv + col] += Iw[3 * k] * w[0] + Iw[3 * k + 1] * w[1] + Iw[3 * k + 2] * w[2] + mb * cr[k];
    }
  }
  return A;
}

std::vector<double> MjOracle::forward_dynamics(const std::vector<double>& q, const std::vector<double>& v,
                                               const std::vector<double>& tau) {
  std::memcpy(d_->qpos, q.data(), sizeof(double) * m_->nq);
  std::memcpy(d_->qvel, v.data(), sizeof(double) * m_->nv);
  std::memcpy(d_->qfrc_applied, tau.data(), sizeof(double) * m_->nv);
  mju_zero(d_->ctrl, m_->nu);
  mj_forward(m_, d_);
  std::vector<double> a(d_->qacc, d_->qacc + m_->nv);
  mju_zero(d_->qfrc_applied, m_->nv);
  return a;
}

double rel_error(const double* a, const double* b, int n, double floor) {
  double e = 0, s = floor;
  for (int i = 0; i < n; ++i) {
    e = std::fmax(e, std::fabs(a[i] - b[i]));
    s = std::fmax(s, std::fabs(b[i]));
  }
  return e / std::fmax(s, 1e-12);
}

}  // namespace hqpctl::test
