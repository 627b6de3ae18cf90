#include "host_sim/plant/mujoco_plant.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <limits>

namespace hqpctl::sim {
namespace {

// MuJoCo's default error handler calls exit(). Ours records the message; the plant checks the
// flag after every call that can fail and turns it into a status.
thread_local std::string g_mj_error;
void on_mujoco_error(const char* msg) { g_mj_error = msg ? msg : "unknown MuJoCo error"; }
void on_mujoco_warning(const char* msg) {
  if (g_mj_error.empty()) g_mj_error = std::string("warning: ") + (msg ? msg : "");
}

bool finite_array(const mjtNum* a, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(a[i])) return false;
  }
  return true;
}

}  // namespace

MujocoPlant::MujocoPlant() = default;

MujocoPlant::~MujocoPlant() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

PlantStatus MujocoPlant::load(const std::string& mjcf_path) {
  mju_user_error = on_mujoco_error;
  mju_user_warning = on_mujoco_warning;
  g_mj_error.clear();
  char err[1000] = {0};
  m_ = mj_loadXML(mjcf_path.c_str(), nullptr, err, sizeof(err));
  if (!m_) {
    error_ = std::string("cannot load ") + mjcf_path + ": " + err;
    return PlantStatus::load_failed;
  }
  d_ = mj_makeData(m_);
  if (!d_ || !g_mj_error.empty()) {
    error_ = "mj_makeData failed: " + g_mj_error;
    return PlantStatus::load_failed;
  }
  if (m_->njnt < 1 || m_->jnt_type[0] != mjJNT_FREE) {
    error_ = "the first joint must be the base's free joint";
    return PlantStatus::bad_model;
  }
  base_body_ = m_->jnt_bodyid[0];
  for (int j = 1; j < m_->njnt; ++j) {
    if (m_->jnt_type[j] != mjJNT_HINGE) {
      error_ = "every joint but the base's must be a hinge";
      return PlantStatus::bad_model;
    }
    joint_qpos_.push_back(m_->jnt_qposadr[j]);
    joint_dof_.push_back(m_->jnt_dofadr[j]);
    const char* name = mj_id2name(m_, mjOBJ_JOINT, j);
    joint_names_.emplace_back(name ? name : ("joint" + std::to_string(j)));
  }
  // Legs: the base's children that carry joints, in model order; every body below one of
  // them belongs to that leg (bodies are numbered parents first).
  body_leg_.assign(static_cast<size_t>(m_->nbody), -1);
  for (int b = 1; b < m_->nbody; ++b) {
    const int parent = m_->body_parentid[b];
    if (parent == base_body_ && m_->body_jntnum[b] > 0) {
      body_leg_[static_cast<size_t>(b)] = static_cast<int>(legs_.size());
      legs_.push_back(b);
    } else if (parent > 0) {
      body_leg_[static_cast<size_t>(b)] = body_leg_[static_cast<size_t>(parent)];
    }
  }
  leg_force_.assign(legs_.size(), {0.0, 0.0, 0.0});
  total_mass_ = 0.0;
  for (int b = 1; b < m_->nbody; ++b) total_mass_ += m_->body_mass[b];
  return PlantStatus::ok;
}

double MujocoPlant::timestep() const { return m_->opt.timestep; }
double MujocoPlant::time() const { return d_->time; }

double MujocoPlant::joint_lower(int i) const {
  const int j = i + 1;
  return m_->jnt_limited[j] ? m_->jnt_range[2 * j] : -std::numeric_limits<double>::infinity();
}
double MujocoPlant::joint_upper(int i) const {
  const int j = i + 1;
  return m_->jnt_limited[j] ? m_->jnt_range[2 * j + 1] : std::numeric_limits<double>::infinity();
}

PlantStatus MujocoPlant::reset(const double* joint_q, double clearance) {
  for (int i = 0; i < num_joints(); ++i) {
    if (!std::isfinite(joint_q[i])) return PlantStatus::invalid_input;
  }
  g_mj_error.clear();
  mj_resetData(m_, d_);
  const int a = m_->jnt_qposadr[0];
  d_->qpos[a + 0] = 0.0;
  d_->qpos[a + 1] = 0.0;
  d_->qpos[a + 2] = 0.0;
  d_->qpos[a + 3] = 1.0;
  d_->qpos[a + 4] = d_->qpos[a + 5] = d_->qpos[a + 6] = 0.0;
  for (int i = 0; i < num_joints(); ++i) d_->qpos[joint_qpos_[static_cast<size_t>(i)]] = joint_q[i];
  mj_kinematics(m_, d_);
  // Lowest point of any leg geom (spheres exactly; other shapes by their bounding radius).
  double lowest = std::numeric_limits<double>::infinity();
  for (int g = 0; g < m_->ngeom; ++g) {
    if (body_leg_[static_cast<size_t>(m_->geom_bodyid[g])] < 0) continue;
    if (m_->geom_contype[g] == 0 && m_->geom_conaffinity[g] == 0) continue;
    const double r = m_->geom_type[g] == mjGEOM_SPHERE ? m_->geom_size[3 * g] : m_->geom_rbound[g];
    lowest = std::fmin(lowest, d_->geom_xpos[3 * g + 2] - r);
  }
  if (!std::isfinite(lowest)) lowest = 0.0;
  d_->qpos[a + 2] = -lowest + clearance;
  for (int v = 0; v < m_->nv; ++v) d_->qfrc_applied[v] = 0.0;
  mj_forward(m_, d_);
  for (auto& f : leg_force_) f = {0.0, 0.0, 0.0};
  return g_mj_error.empty() ? PlantStatus::ok : PlantStatus::unstable;
}

bool MujocoPlant::keyframe_joints(const std::string& name, std::vector<double>* q) const {
  const int k = mj_name2id(m_, mjOBJ_KEY, name.c_str());
  if (k < 0) return false;
  q->resize(static_cast<size_t>(num_joints()));
  for (int i = 0; i < num_joints(); ++i) {
    (*q)[static_cast<size_t>(i)] = m_->key_qpos[k * m_->nq + joint_qpos_[static_cast<size_t>(i)]];
  }
  return true;
}

double MujocoPlant::joint_torque_limit(int i) const {
  const int j = i + 1;
  for (int a = 0; a < m_->nu; ++a) {
    if (m_->actuator_trntype[a] == mjTRN_JOINT && m_->actuator_trnid[2 * a] == j && m_->actuator_ctrllimited[a]) {
      const double g = std::fabs(m_->actuator_gear[6 * a]);
      return g * std::fmax(std::fabs(m_->actuator_ctrlrange[2 * a]), std::fabs(m_->actuator_ctrlrange[2 * a + 1]));
    }
  }
  return std::numeric_limits<double>::infinity();
}

double MujocoPlant::joint_q(int i) const { return d_->qpos[joint_qpos_[static_cast<size_t>(i)]]; }
double MujocoPlant::joint_qd(int i) const { return d_->qvel[joint_dof_[static_cast<size_t>(i)]]; }

BaseState MujocoPlant::base() const {
  BaseState b;
  const int a = m_->jnt_qposadr[0];
  const int v = m_->jnt_dofadr[0];
  for (int k = 0; k < 3; ++k) b.position[static_cast<size_t>(k)] = d_->qpos[a + k];
  for (int k = 0; k < 4; ++k) b.quat_wxyz[static_cast<size_t>(k)] = d_->qpos[a + 3 + k];
  for (int k = 0; k < 3; ++k) b.linear_vel_world[static_cast<size_t>(k)] = d_->qvel[v + k];
  for (int k = 0; k < 3; ++k) b.angular_vel_body[static_cast<size_t>(k)] = d_->qvel[v + 3 + k];
  return b;
}

PlantStatus MujocoPlant::set_joint_torque(int i, double tau) {
  if (i < 0 || i >= num_joints() || !std::isfinite(tau)) return PlantStatus::invalid_input;
  d_->qfrc_applied[joint_dof_[static_cast<size_t>(i)]] = tau;
  return PlantStatus::ok;
}

void MujocoPlant::set_base_push(const std::array<double, 3>& force_world) {
  for (int k = 0; k < 3; ++k) d_->xfrc_applied[6 * base_body_ + k] = force_world[static_cast<size_t>(k)];
}

PlantStatus MujocoPlant::step() {
  g_mj_error.clear();
  mj_step(m_, d_);
  compute_leg_forces();
  if (!g_mj_error.empty()) {
    error_ = g_mj_error;
    return PlantStatus::unstable;
  }
  if (!finite_array(d_->qpos, m_->nq) || !finite_array(d_->qvel, m_->nv)) {
    error_ = "non-finite state";
    return PlantStatus::unstable;
  }
  return PlantStatus::ok;
}

void MujocoPlant::compute_leg_forces() {
  for (auto& f : leg_force_) f = {0.0, 0.0, 0.0};
  base_contact_ = false;
  for (int c = 0; c < d_->ncon; ++c) {
    const mjContact& con = d_->contact[c];
    const int b1 = m_->geom_bodyid[con.geom1];
    const int b2 = m_->geom_bodyid[con.geom2];
    // Ground contacts only: one side is a world geom, the other a leg's.
    int leg = -1;
    double sign = 1.0;
    if (b1 == 0 && body_leg_[static_cast<size_t>(b2)] >= 0) {
      leg = body_leg_[static_cast<size_t>(b2)];
      sign = 1.0;  // the contact frame's normal points from geom1 (ground) to geom2 (foot)
    } else if (b2 == 0 && body_leg_[static_cast<size_t>(b1)] >= 0) {
      leg = body_leg_[static_cast<size_t>(b1)];
      sign = -1.0;
    }
    if (leg < 0) {
      if ((b1 == 0) != (b2 == 0)) base_contact_ = true;  // ground against a non-leg body
      continue;
    }
    mjtNum local[6];
    mj_contactForce(m_, d_, c, local);
    // World force = frameᵀ · local (the frame's rows are the contact axes).
    for (int k = 0; k < 3; ++k) {
      double w = 0.0;
      for (int r = 0; r < 3; ++r) w += con.frame[3 * r + k] * local[r];
      leg_force_[static_cast<size_t>(leg)][static_cast<size_t>(k)] += sign * w;
    }
  }
}

double base_tilt(const BaseState& b) {
  const double x = b.quat_wxyz[1];
  const double y = b.quat_wxyz[2];
  const double n2 = b.quat_wxyz[0] * b.quat_wxyz[0] + x * x + y * y + b.quat_wxyz[3] * b.quat_wxyz[3];
  const double r22 = 1.0 - 2.0 * (x * x + y * y) / (n2 > 0.0 ? n2 : 1.0);
  return std::acos(std::fmax(-1.0, std::fmin(1.0, r22)));
}

}  // namespace hqpctl::sim
