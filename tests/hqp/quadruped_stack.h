#pragma once
// A stack shaped like the quadruped whole-body controller (host-only test/benchmark data, no
// heap): x = [u_dot (18); f (12)], 30 variables.
//   level 0: 6 floating-base dynamics equalities  M_u u_dot + h_u = J_u' f
//            12 two-sided torque limits           tau_min <= M_a u_dot + h_a - J_a' f <= tau_max
//            20 friction rows (4 pyramid faces + f_z >= f_min per foot)
//   level 1: 12 foot equalities (stance feet do not accelerate: J_c u_dot = -Jdot u)
//   level 2: 6 base pose equalities (PD on the base acceleration)
//   level 3: 18 posture equalities (PD on every generalized acceleration)
// The robot data are random but shaped (SPD mass matrix, a leg's joints only move its foot,
// gravity load ~ 13.7 kg); `phase` drifts every quantity slowly and smoothly (a control loop),
// `seed` picks the robot/configuration.
#include <cmath>
#include <cstdint>

#include "core/hqp/stack.h"

namespace hqpctl::test {

struct QuadrupedData {
  double M[18][18];
  double h[18];
  double J[12][18];  // contact Jacobians of the 4 feet (3 rows each)
  double Jdu[12];    // Jdot u
  double tau_max[12];
  double base_ref[6];
  double posture_ref[18];
  double mu;
};

class QuadrupedGenerator {
 public:
  explicit QuadrupedGenerator(std::uint32_t seed) : state_(seed * 2654435761u + 12345u) {
    for (int i = 0; i < 18; ++i)
      for (int j = 0; j < 18; ++j) base_M_[i][j] = gauss() * 0.3;
    for (int i = 0; i < 18; ++i) base_h_[i] = gauss() * 2.0;
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 18; ++j) base_J_[i][j] = gauss() * 0.4;
    for (int i = 0; i < 12; ++i) base_Jdu_[i] = gauss();
    for (int i = 0; i < 6; ++i) base_ref_[i] = gauss() * 3.0;
    for (int i = 0; i < 18; ++i) base_post_[i] = gauss() * 6.0;
    for (int i = 0; i < 40; ++i) freq_[i] = 0.5 + uniform();
  }

  /// Data at time `phase` (radians of the slowest drift; 1 ms steps ~ 0.002).
  void data(double phase, QuadrupedData& d) const {
    const double e = 0.05;  // relative drift amplitude
    double B[18][18];
    for (int i = 0; i < 18; ++i)
      for (int j = 0; j < 18; ++j) B[i][j] = base_M_[i][j] * (1.0 + e * std::sin(freq_[(i + j) % 40] * phase));
    // M = B B' / 18 + diag: SPD; base block heavier (13.7 kg, inertia ~0.3)
    for (int i = 0; i < 18; ++i)
      for (int j = 0; j < 18; ++j) {
        double s = 0.0;
        for (int l = 0; l < 18; ++l) s += B[i][l] * B[j][l];
        d.M[i][j] = s / 18.0;
      }
    for (int i = 0; i < 3; ++i) d.M[i][i] += 13.7;
    for (int i = 3; i < 6; ++i) d.M[i][i] += 0.4;
    for (int i = 6; i < 18; ++i) d.M[i][i] += 0.05;
    for (int i = 0; i < 18; ++i) d.h[i] = base_h_[i] * (1.0 + e * std::sin(freq_[i] * phase + 1.0));
    d.h[2] += 13.7 * 9.81;  // gravity on the base
    for (int f = 0; f < 4; ++f)
      for (int r = 0; r < 3; ++r) {
        const int i = 3 * f + r;
        for (int j = 0; j < 18; ++j) {
          const bool base = j < 6;
          const bool own_leg = j >= 6 + 3 * f && j < 9 + 3 * f;
          double v = 0.0;
          if (base) v = (j == r ? 1.0 : 0.0) + 0.3 * base_J_[i][j];
          if (own_leg) v = base_J_[i][j] + (j - 6 - 3 * f == r ? 0.3 : 0.0);
          d.J[i][j] = v * (1.0 + e * std::sin(freq_[(i + 2 * j) % 40] * phase + 2.0));
        }
        d.Jdu[i] = base_Jdu_[i] * (1.0 + e * std::sin(freq_[i + 18] * phase));
      }
    for (int j = 0; j < 12; ++j) d.tau_max[j] = 18.0;
    for (int i = 0; i < 6; ++i) d.base_ref[i] = base_ref_[i] * (1.0 + 3 * e * std::sin(freq_[i + 3] * phase + 0.5));
    for (int i = 0; i < 18; ++i) d.posture_ref[i] = base_post_[i] * (1.0 + 3 * e * std::sin(freq_[i + 7] * phase));
    d.mu = 0.6;
  }

  template <typename T, int NX, int NL, int ME, int MI>
  static bool fill(const QuadrupedData& d, hqp::Stack<T, NX, NL, ME, MI>& s) {
    static_assert(NX >= 30 && NL >= 4, "quadruped stack needs 30 variables and 4 levels");
    if (!s.reset(30)) return false;
    // level 0: dynamics, torque limits, friction
    s.add_level();
    for (int i = 0; i < 6; ++i) {
      T* a = s.add_equality(T(-d.h[i]));
      if (!a) return false;
      for (int j = 0; j < 18; ++j) a[j] = T(d.M[i][j]);
      for (int c = 0; c < 12; ++c) a[18 + c] = T(-d.J[c][i]);
    }
    for (int k = 0; k < 12; ++k) {
      const int i = 6 + k;
      T* c = s.add_inequality(T(-d.tau_max[k] - d.h[i]), T(d.tau_max[k] - d.h[i]));
      if (!c) return false;
      for (int j = 0; j < 18; ++j) c[j] = T(d.M[i][j]);
      for (int l = 0; l < 12; ++l) c[18 + l] = T(-d.J[l][i]);
    }
    for (int f = 0; f < 4; ++f) {
      const int fx = 18 + 3 * f, fy = fx + 1, fz = fx + 2;
      for (int face = 0; face < 4; ++face) {
        T* c = s.add_inequality(T(-hqp::kInfinity), T(0));
        if (!c) return false;
        c[face < 2 ? fx : fy] = T(face % 2 == 0 ? 1.0 : -1.0);
        c[fz] = T(-d.mu);
      }
      T* c = s.add_inequality(T(5.0), T(hqp::kInfinity));
      if (!c) return false;
      c[fz] = T(1);
    }
    // level 1: stance feet do not accelerate
    s.add_level();
    for (int i = 0; i < 12; ++i) {
      T* a = s.add_equality(T(-d.Jdu[i]));
      if (!a) return false;
      for (int j = 0; j < 18; ++j) a[j] = T(d.J[i][j]);
    }
    // level 2: base pose
    s.add_level();
    for (int i = 0; i < 6; ++i) {
      T* a = s.add_equality(T(d.base_ref[i]));
      if (!a) return false;
      a[i] = T(1);
    }
    // level 3: posture (every generalized acceleration)
    s.add_level();
    for (int i = 0; i < 18; ++i) {
      T* a = s.add_equality(T(d.posture_ref[i]));
      if (!a) return false;
      a[i] = T(1);
    }
    return true;
  }

 private:
  double uniform() {
    state_ = state_ * 1664525u + 1013904223u;
    return (state_ >> 8) * (1.0 / 16777216.0);
  }
  double gauss() {
    const double u1 = uniform() + 1e-12, u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  std::uint32_t state_;
  double base_M_[18][18];
  double base_h_[18];
  double base_J_[12][18];
  double base_Jdu_[12];
  double base_ref_[6];
  double base_post_[18];
  double freq_[40];
};

}  // namespace hqpctl::test
