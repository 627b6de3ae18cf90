#pragma once
// What the humanoid parts of wbc_bench share: the slowly swaying state both controllers are timed
// on (no plant: a QP's warm start sees a slowly changing problem, as in closed loop), and the
// order statistics of the per-step samples.
#include <algorithm>
#include <cmath>
#include <vector>

namespace hqpctl::bench {

/// State at time t [s] around the stand configuration q0: base height and sideways shift, hip,
/// knee and arm joints on sines, with the matching velocities (v is d/dt of q on those entries).
template <class Config, class Tangent, class S>
void humanoid_sway(const Config& q0, S t, Config& q, Tangent& v) {
  q(1) = q0(1) + S(0.01) * std::sin(S(1.3) * t);
  v(1) = S(0.013) * std::cos(S(1.3) * t);
  q(2) = q0(2) + S(0.005) * std::sin(S(2) * t);
  v(2) = S(0.01) * std::cos(S(2) * t);
  for (int j : {9, 10, 15, 16, 20, 26}) {
    q(j + 1) = q0(j + 1) + S(0.03) * std::sin(S(1.7) * t + S(j));
    v(j) = S(0.051) * std::cos(S(1.7) * t + S(j));
  }
}

inline double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
inline double p99_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[(v.size() * 99) / 100];
}
inline double max_of(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

}  // namespace hqpctl::bench
