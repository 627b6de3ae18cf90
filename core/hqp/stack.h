#pragma once
// Stack<T, NX, NL, ME, MI>: fixed-capacity storage of a priority stack (no heap). NX variables,
// NL levels, ME equality rows and MI inequality rows in total over all levels (rows live in two
// pools, levels are ranges of them, so contacts switching on and off only change counts).
//
//   hqp::Stack<double, 30, 4, 48, 44> s;
//   s.reset(30);
//   s.add_level();                                  // level 0 (highest priority)
//   double* a = s.add_equality(b0);                 // a zeroed row to fill, or nullptr if full
//   double* c = s.add_inequality(lo, hi);           // lo <= c x <= hi (+-kInfinity = none)
//   s.add_level(); ...
//   solver.solve(s);
#include "core/hqp/stack_view.h"

namespace hqpctl::hqp {

template <typename T, int NX, int NL, int ME, int MI>
class Stack {
  static_assert(NX > 0 && NL > 0 && ME >= 0 && MI >= 0, "bad capacity");

 public:
  using Scalar = T;
  static constexpr int kMaxVariables = NX;
  static constexpr int kMaxLevels = NL;
  static constexpr int kMaxEqRows = ME;
  static constexpr int kMaxInRows = MI;

  Stack() { reset(NX); }

  /// Empties the stack and sets the number of variables. False if nx is not in [1, NX].
  bool reset(int nx) {
    if (nx < 1 || nx > NX) return false;
    nx_ = nx;
    num_levels_ = 0;
    eq_begin_[0] = 0;
    in_begin_[0] = 0;
    return true;
  }

  /// Opens a new (lower-priority) level; rows added next belong to it. -1 when full.
  int add_level() {
    if (num_levels_ >= NL) return -1;
    eq_begin_[num_levels_ + 1] = eq_begin_[num_levels_];
    in_begin_[num_levels_ + 1] = in_begin_[num_levels_];
    return num_levels_++;
  }

  /// Appends sqrt(weight) (a x - b) = v to the last level; returns the zeroed row a (nx
  /// entries) to fill, or nullptr when the pool is full or there is no level.
  T* add_equality(T b, T weight = T(1)) {
    if (num_levels_ == 0 || eq_begin_[num_levels_] >= ME) return nullptr;
    const int i = eq_begin_[num_levels_]++;
    b_[i] = b;
    we_[i] = weight;
    T* row = A_ + i * NX;
    for (int j = 0; j < NX; ++j) row[j] = T(0);
    return row;
  }

  /// Appends lo <= c x - w <= hi (slack weight `weight`) to the last level; returns c.
  T* add_inequality(T lo, T hi, T weight = T(1)) {
    if (num_levels_ == 0 || in_begin_[num_levels_] >= MI) return nullptr;
    const int i = in_begin_[num_levels_]++;
    lo_[i] = lo;
    hi_[i] = hi;
    wi_[i] = weight;
    T* row = C_ + i * NX;
    for (int j = 0; j < NX; ++j) row[j] = T(0);
    return row;
  }

  int nx() const { return nx_; }
  int num_levels() const { return num_levels_; }
  int num_eq(int p) const { return eq_begin_[p + 1] - eq_begin_[p]; }
  int num_in(int p) const { return in_begin_[p + 1] - in_begin_[p]; }

  /// Row access for in-place updates between solves (row index within level p).
  T* eq_row(int p, int i) { return A_ + (eq_begin_[p] + i) * NX; }
  T& eq_rhs(int p, int i) { return b_[eq_begin_[p] + i]; }
  T* in_row(int p, int i) { return C_ + (in_begin_[p] + i) * NX; }
  T& in_lo(int p, int i) { return lo_[in_begin_[p] + i]; }
  T& in_hi(int p, int i) { return hi_[in_begin_[p] + i]; }

  StackView<T> view() const {
    StackView<T> v;
    v.nx = nx_;
    v.num_levels = num_levels_;
    v.A = A_;
    v.lda = NX;
    v.b = b_;
    v.eq_weight = we_;
    v.C = C_;
    v.ldc = NX;
    v.lo = lo_;
    v.hi = hi_;
    v.in_weight = wi_;
    v.eq_begin = eq_begin_;
    v.in_begin = in_begin_;
    return v;
  }

 private:
  static constexpr int kME = ME > 0 ? ME : 1;  // zero-size arrays are not C++
  static constexpr int kMI = MI > 0 ? MI : 1;
  int nx_ = 0;
  int num_levels_ = 0;
  int eq_begin_[NL + 1];
  int in_begin_[NL + 1];
  T A_[kME * NX];
  T b_[kME];
  T we_[kME];
  T C_[kMI * NX];
  T lo_[kMI];
  T hi_[kMI];
  T wi_[kMI];
};

}  // namespace hqpctl::hqp
