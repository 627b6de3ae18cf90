#pragma once
// Reproducible random numbers for the adversarial QP campaign: SplitMix64 (Steele, Lea, Flood
// 2014), the same sequence on every platform and compiler. Every case is generated from its
// own seed (campaign seed, family, case index), so a case can be regenerated from those
// three numbers alone.
#include <cmath>
#include <cstdint>

namespace hqpctl::qp_adv {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double unit() { return static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0); }
  /// Uniform in [a, b).
  double uniform(double a, double b) { return a + (b - a) * unit(); }
  /// Uniform integer in [a, b] (inclusive).
  int integer(int a, int b) { return a + static_cast<int>(next() % static_cast<std::uint64_t>(b - a + 1)); }
  /// True with probability p.
  bool chance(double p) { return unit() < p; }
  /// Standard normal (Box-Muller; one value per call, the second is discarded for simplicity).
  double normal() {
    double u1 = unit();
    if (u1 < 1e-300) u1 = 1e-300;
    const double u2 = unit();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  /// 10^uniform(lo, hi).
  double log_uniform(double lo_exp, double hi_exp) { return std::pow(10.0, uniform(lo_exp, hi_exp)); }
  /// +1 or -1.
  double sign() { return (next() & 1U) ? 1.0 : -1.0; }

 private:
  std::uint64_t s_;
};

/// Seed of case `index` of family `family` in a campaign with seed `seed` (a SplitMix64 mix
/// of the three, so neighbouring indices give unrelated streams).
inline std::uint64_t case_seed(std::uint64_t seed, int family, std::uint64_t index) {
  Rng r(seed ^ (0xD1B54A32D192ED03ULL * static_cast<std::uint64_t>(family + 1)));
  r.next();
  Rng r2(r.next() ^ (index * 0xA24BAED4963EE407ULL));
  r2.next();
  return r2.next();
}

}  // namespace hqpctl::qp_adv
