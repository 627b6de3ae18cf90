#include "mujoco_quadruped.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace hqpctl::wbc::test {
namespace {

// MuJoCo's default error handler calls exit(): make errors fail the test loudly instead.
void mujoco_error(const char* msg) {
  std::fprintf(stderr, "MuJoCo error: %s\n", msg);
  std::abort();
}

const char* const kFootNames[kNumFeet] = {"FL_foot", "FR_foot", "RL_foot", "RR_foot"};

struct Cache {
  std::string path;
  mjModel* model = nullptr;
  std::string error;
};

Cache& cache() {
  static Cache c;
  return c;
}

}  // namespace

bool MujocoQuadruped::preload(const std::string& xml_path) {
  Cache& c = cache();
  if (c.model != nullptr && c.path == xml_path) return true;
  mju_user_error = mujoco_error;
  char err[1000] = "";
  mjModel* m = mj_loadXML(xml_path.c_str(), nullptr, err, sizeof(err));
  if (m == nullptr) {
    c.error = std::string("mj_loadXML(") + xml_path + "): " + err;
    return false;
  }
  if (c.model != nullptr) mj_deleteModel(c.model);
  c.model = m;
  c.path = xml_path;
  return true;
}

MujocoQuadruped::MujocoQuadruped(const std::string& xml_path) {
  if (!preload(xml_path)) {
    error_ = cache().error;
    return;
  }
  m_ = mj_copyModel(nullptr, cache().model);
  if (m_->nq != kNq || m_->nv != kNv || m_->nu != kNumJoints) {
    error_ = "unexpected model dimensions";
    mj_deleteModel(m_);
    m_ = nullptr;
    return;
  }
  d_ = mj_makeData(m_);
  scratch_ = mj_makeData(m_);
  for (int k = 0; k < kNumFeet; ++k) {
    foot_site_[k] = mj_name2id(m_, mjOBJ_SITE, kFootNames[k]);
    foot_geom_[k] = mj_name2id(m_, mjOBJ_GEOM, kFootNames[k]);
  }
  trunk_body_ = mj_name2id(m_, mjOBJ_BODY, "trunk");
  mj_forward(m_, d_);
}

MujocoQuadruped::~MujocoQuadruped() {
  if (scratch_) mj_deleteData(scratch_);
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

bool MujocoQuadruped::reset_keyframe(const char* name) {
  const int key = mj_name2id(m_, mjOBJ_KEY, name);
  if (key < 0) return false;
  mj_resetDataKeyframe(m_, d_, key);
  mj_forward(m_, d_);
  return true;
}

WbcState<double> MujocoQuadruped::state() const {
  WbcState<double> s;
  for (int i = 0; i < kNq; ++i) s.q(i) = d_->qpos[i];
  for (int i = 0; i < kNv; ++i) s.u(i) = d_->qvel[i];
  return s;
}

void MujocoQuadruped::set_state(const WbcState<double>& s) {
  for (int i = 0; i < kNq; ++i) d_->qpos[i] = s.q(i);
  for (int i = 0; i < kNv; ++i) d_->qvel[i] = s.u(i);
  mj_forward(m_, d_);
}

void MujocoQuadruped::site_jacobian(const mjData* d, int site, Eigen::Matrix<double, 3, kNv>& J) const {
  double jacp[3 * kNv];
  mj_jacSite(m_, d, jacp, nullptr, site);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < kNv; ++c) J(r, c) = jacp[r * kNv + c];
}

void MujocoQuadruped::fill_quantities(WbcModelQuantities<double>& out) {
  double M[kNv * kNv];
  mj_fullM(m_, M, d_->qM);
  for (int r = 0; r < kNv; ++r)
    for (int c = 0; c < kNv; ++c) out.M(r, c) = M[r * kNv + c];
  for (int i = 0; i < kNv; ++i) out.h(i) = d_->qfrc_bias[i] - d_->qfrc_passive[i];
  out.total_mass = total_mass();
  Eigen::Matrix<double, kNv, 1> u;
  for (int i = 0; i < kNv; ++i) u(i) = d_->qvel[i];
  const double eps = 1e-6;
  for (int k = 0; k < kNumFeet; ++k) {
    site_jacobian(d_, foot_site_[k], out.J_foot[k]);
    for (int i = 0; i < 3; ++i) out.foot_pos[k](i) = d_->site_xpos[3 * foot_site_[k] + i];
  }
  // J̇u = d/dt (J(q(t))) u along q' = u: central difference of J.
  Eigen::Matrix<double, 3, kNv> Jp[kNumFeet];
  Eigen::Matrix<double, 3, kNv> Jm[kNumFeet];
  for (int sgn = -1; sgn <= 1; sgn += 2) {
    std::memcpy(scratch_->qpos, d_->qpos, sizeof(double) * kNq);
    mj_integratePos(m_, scratch_->qpos, d_->qvel, sgn * eps);
    mj_kinematics(m_, scratch_);
    mj_comPos(m_, scratch_);
    for (int k = 0; k < kNumFeet; ++k) site_jacobian(scratch_, foot_site_[k], sgn > 0 ? Jp[k] : Jm[k]);
  }
  for (int k = 0; k < kNumFeet; ++k) out.Jdot_u_foot[k] = (Jp[k] - Jm[k]) * u / (2 * eps);
}

void MujocoQuadruped::step(const JointCommands<double>& cmd) {
  for (int i = 0; i < kNumJoints; ++i) {
    const JointCommand<double>& c = cmd.joint[i];
    const double q = d_->qpos[7 + i];
    const double qd = d_->qvel[6 + i];
    d_->ctrl[i] = c.tau_ff + c.kp * (c.q_des - q) + c.kd * (c.qd_des - qd);
  }
  mj_step(m_, d_);
  mj_forward(m_, d_);
}

std::array<Eigen::Vector3d, kNumFeet> MujocoQuadruped::foot_contact_forces() const {
  std::array<Eigen::Vector3d, kNumFeet> f;
  for (auto& x : f) x.setZero();
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    for (int k = 0; k < kNumFeet; ++k) {
      const bool g1 = c.geom1 == foot_geom_[k];
      const bool g2 = c.geom2 == foot_geom_[k];
      if (!g1 && !g2) continue;
      double local[6];
      mj_contactForce(m_, d_, i, local);
      // c.frame rows are the contact axes (normal first) in world coordinates; the force is the
      // one geom1 exerts on geom2 along the normal pointing from geom1 to geom2.
      Eigen::Vector3d w = Eigen::Vector3d::Zero();
      for (int a = 0; a < 3; ++a)
        for (int r = 0; r < 3; ++r) w(r) += c.frame[3 * a + r] * local[a];
      f[k] += g2 ? w : Eigen::Vector3d(-w);
    }
  }
  return f;
}

bool MujocoQuadruped::foot_in_contact(int k) const {
  for (int i = 0; i < d_->ncon; ++i) {
    if (d_->contact[i].geom1 == foot_geom_[k] || d_->contact[i].geom2 == foot_geom_[k]) return true;
  }
  return false;
}

Eigen::Matrix<double, 6, kNv> MujocoQuadruped::centroidal_matrix() const {
  Eigen::Matrix<double, 6, kNv> A = Eigen::Matrix<double, 6, kNv>::Zero();
  const Eigen::Vector3d c = com();
  for (int b = 1; b < m_->nbody; ++b) {
    double jacp[3 * kNv];
    double jacr[3 * kNv];
    mj_jacBodyCom(m_, d_, jacp, jacr, b);
    Eigen::Matrix<double, 3, kNv> Jp;
    Eigen::Matrix<double, 3, kNv> Jr;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < kNv; ++k) {
        Jp(r, k) = jacp[r * kNv + k];
        Jr(r, k) = jacr[r * kNv + k];
      }
    Eigen::Matrix3d R;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) R(r, k) = d_->ximat[9 * b + 3 * r + k];
    const Eigen::Vector3d diag(m_->body_inertia[3 * b], m_->body_inertia[3 * b + 1], m_->body_inertia[3 * b + 2]);
    const Eigen::Matrix3d Iw = R * diag.asDiagonal() * R.transpose();
    const double mb = m_->body_mass[b];
    const Eigen::Vector3d cb(d_->xipos[3 * b], d_->xipos[3 * b + 1], d_->xipos[3 * b + 2]);
    Eigen::Matrix3d skew;
    const Eigen::Vector3d r = cb - c;
    skew << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    A.topRows<3>() += mb * Jp;
    A.bottomRows<3>() += Iw * Jr + mb * skew * Jp;
  }
  return A;
}

double MujocoQuadruped::total_mass() const {
  double m = 0;
  for (int b = 0; b < m_->nbody; ++b) m += m_->body_mass[b];
  return m;
}

Eigen::Vector3d MujocoQuadruped::com() const {
  return Eigen::Vector3d(d_->subtree_com[3 * trunk_body_], d_->subtree_com[3 * trunk_body_ + 1],
                         d_->subtree_com[3 * trunk_body_ + 2]);
}

}  // namespace hqpctl::wbc::test
