#pragma once
// Minimum-jerk interpolation s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 on tau = t / T in [0, 1]:
// zero velocity and acceleration at both ends, so references start and stop without jumps.
namespace hqpctl::wbc {

template <typename Scalar>
struct MinJerk {
  Scalar s = Scalar(0);    // position fraction
  Scalar sd = Scalar(0);   // ds/dt [1/s]
  Scalar sdd = Scalar(0);  // d2s/dt2 [1/s^2]
};

template <typename Scalar>
MinJerk<Scalar> min_jerk(Scalar t, Scalar duration) {
  MinJerk<Scalar> r;
  if (!(duration > Scalar(0)) || t >= duration) {
    r.s = Scalar(1);
    return r;
  }
  if (t <= Scalar(0)) return r;
  const Scalar x = t / duration;
  const Scalar x2 = x * x;
  const Scalar x3 = x2 * x;
  r.s = x3 * (Scalar(10) - Scalar(15) * x + Scalar(6) * x2);
  r.sd = Scalar(30) * x2 * (Scalar(1) - Scalar(2) * x + x2) / duration;
  r.sdd = Scalar(60) * x * (Scalar(1) - Scalar(3) * x + Scalar(2) * x2) / (duration * duration);
  return r;
}

}  // namespace hqpctl::wbc
