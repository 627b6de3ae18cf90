#pragma once
// Size-erased, read-only view of a priority stack: what the algorithms take (compiled once per
// scalar). Level p owns equality rows [eq_begin[p], eq_begin[p+1]) and inequality rows
// [in_begin[p], in_begin[p+1]) of two row pools:
//   equality   sqrt(we_i) (A_i x - b_i) = v_i            (minimize |v|^2 within the level)
//   inequality lo_i <= C_i x - w_i <= hi_i               (minimize sum wi_i w_i^2)
// A bound with |value| >= kInfinity (1e20) is absent; lo_i == hi_i is allowed (a soft equality
// expressed as an inequality). Matrices are row-major with a leading dimension.
namespace hqpctl::hqp {

inline constexpr double kInfinity = 1e20;

template <typename T>
struct StackView {
  int nx = 0;            ///< variables
  int num_levels = 0;    ///< levels, highest priority first
  const T* A = nullptr;  ///< equality pool, row i at A + i * lda
  int lda = 0;
  const T* b = nullptr;
  const T* eq_weight = nullptr;  ///< per equality row, >= 0 (null = all 1)
  const T* C = nullptr;          ///< inequality pool, row i at C + i * ldc
  int ldc = 0;
  const T* lo = nullptr;
  const T* hi = nullptr;
  const T* in_weight = nullptr;   ///< per inequality row slack weight, > 0 (null = all 1)
  const int* eq_begin = nullptr;  ///< num_levels + 1 offsets into the equality pool
  const int* in_begin = nullptr;  ///< num_levels + 1 offsets into the inequality pool

  int num_eq(int p) const { return eq_begin[p + 1] - eq_begin[p]; }
  int num_in(int p) const { return in_begin[p + 1] - in_begin[p]; }
  int total_eq() const { return eq_begin[num_levels]; }
  int total_in() const { return in_begin[num_levels]; }
};

}  // namespace hqpctl::hqp
