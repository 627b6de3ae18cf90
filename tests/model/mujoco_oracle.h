#pragma once
// Host-only test helper: a MuJoCo model/data pair used as the independent reference for
// core/model. Everything here is MuJoCo's own computation; nothing comes from core/model.
#include <mujoco/mujoco.h>

#include <random>
#include <vector>

namespace hqpctl::test {

class MjOracle {
 public:
  explicit MjOracle(const char* xml_path);
  ~MjOracle();
  MjOracle(const MjOracle&) = delete;
  MjOracle& operator=(const MjOracle&) = delete;

  bool ok() const { return m_ != nullptr; }
  int nq() const { return m_->nq; }
  int nv() const { return m_->nv; }
  mjModel* m() const { return m_; }
  mjData* d() const { return d_; }

  /// Random state: base position in [-1,1]^3, uniform random unit quaternion, joints uniform in
  /// their range (or [-pi, pi]), velocities uniform in [-vmax, vmax].
  void random_state(std::mt19937& rng, double vmax, std::vector<double>& q, std::vector<double>& v) const;

  /// mj_forward at (q, v), contacts and constraints disabled (pure rigid-body quantities).
  void forward(const std::vector<double>& q, const std::vector<double>& v);

  std::vector<double> full_mass_matrix() const;  ///< nv x nv, row-major (mj_fullM)
  std::vector<double> bias() const;              ///< qfrc_bias
  /// Site Jacobian at the current state: 6 x nv row-major, rows [jacp; jacr] (world axes).
  std::vector<double> site_jacobian(int site) const;
  /// Site acceleration at qacc = 0 with gravity switched off: [linear; angular] world axes
  /// (classical linear acceleration of the site origin), from mj_rnePostConstraint +
  /// mj_objectAcceleration. Calls forward() itself.
  std::vector<double> site_bias_acceleration(const std::vector<double>& q, const std::vector<double>& v, int site);
  /// Centroidal momentum matrix 6 x nv row-major from MuJoCo's body-com Jacobians:
  /// sum_i [m_i Jp_i; I_i^world Jr_i + m_i (c_i - G) x Jp_i], G = subtree_com of the root.
  std::vector<double> centroidal_matrix() const;
  /// Rate of [linear momentum; angular momentum about the CoM] at qacc = 0 without gravity,
  /// from every body's com acceleration and angular velocity/acceleration (mj_objectVelocity /
  /// mj_objectAcceleration of mjOBJ_BODY after mj_rnePostConstraint). Calls forward() itself.
  std::vector<double> centroidal_bias(const std::vector<double>& q, const std::vector<double>& v);
  /// qacc of MuJoCo with tau applied (no contacts, limits, passive forces): M^-1 (tau - bias).
  std::vector<double> forward_dynamics(const std::vector<double>& q, const std::vector<double>& v,
                                       const std::vector<double>& tau);

 private:
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
};

/// max |a - b| / max(max |b|, floor) (floor at least 1e-12).
double rel_error(const double* a, const double* b, int n, double floor = 0.0);

}  // namespace hqpctl::test
