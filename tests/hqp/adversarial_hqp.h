#pragma once
// Adversarial HQP cases for the campaign (test_hqp_adversarial, hqp_campaign): random
// degenerate stacks and solver settings, each reproducible from its seed.
//   - rows: Gaussian, sparse, zero, duplicates (scaled) of earlier rows of any level, linear
//     combinations of earlier rows (rank-deficient equalities, dependent rows across levels),
//     near-dependent rows (a combination plus a 1e-13..1e-5 perturbation);
//   - scales: rows scaled 10^±6, variables scaled 10^±3, whole stacks 10^±8;
//   - targets and bounds: consistent with a point x0, conflicting (levels fight each other),
//     boxes around another point, contradictory pairs, lo == hi, tiny boxes, free rows, one
//     level made infeasible against the levels above it; empty levels, zero levels;
//   - weights: zero, 1, 10^±3;
//   - planted invalid input (NaN/Inf entries, huge magnitudes, l > u, lo = +inf, hi = -inf,
//     negative or NaN weights): the solve must say kInvalidInput;
//   - solver settings: tiny QP iteration caps, warm start on/off, slack regularization off;
//   - garbage warm starts: the same solver first solves 1-3 other stacks of the same shape
//     (their working sets are reused), a stack with NaN in it, or a perturbed copy.
//   - the quadruped-shaped stack of quadruped_stack.h (30 variables, friction and torque rows in
//     level 1) under tiny iteration caps.
#include <cstdint>
#include <string>
#include <vector>

#include "dense_stack.h"

namespace hqpctl::test {

struct AdversarialCase {
  std::uint64_t seed = 0;
  DenseStack stack;
  std::vector<DenseStack> prelude;  ///< solved first by the same solver (warm-start garbage)
  bool expect_invalid = false;      ///< invalid input was planted
  bool level0_feasible = false;     ///< level 0's rows all hold at a point (by construction)
  bool scaled = false;              ///< rows scaled beyond 10^±2, variables or the stack scaled
  bool near_dependent = false;      ///< a row within 1e-13..1e-5 (relative) of the others' span
  bool well_posed = false;          ///< no near-dependent rows, moderate scales, tiny sizes:
                                    ///< comparable with the brute force
  bool quadruped = false;
  int max_qp_iterations = 0;  ///< hqp::Options::max_qp_iterations
  bool warm_start = true;
  double slack_regularization = 1e-9;
  std::string features;  ///< what was planted, for failure messages
};

/// The case of this seed (deterministic).
AdversarialCase make_case(std::uint64_t seed);

}  // namespace hqpctl::test
