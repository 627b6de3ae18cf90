// A 3-variable QP with one equality and one active inequality, solved by hand:
//
//   minimize (x1-1)^2 + (x2-2)^2 + (x3-3)^2   (= 1/2 x'(2I)x + q'x + 14, q = -2 (1,2,3))
//   subject to x1 + x2 + x3 = 3,  x3 <= 1.5,  x1 >= 0.
//
// Without x3 <= 1.5 the optimum is the projection of (1,2,3) on the plane: (0,1,2), which
// violates x3 <= 1.5. With x3 = 1.5: minimise (x1-1)^2 + (x2-2)^2 on x1 + x2 = 1.5, i.e.
// (1,2) - 0.75 (1,1) = (0.25, 1.25). x1 = 0.25 > 0, so x1 >= 0 is inactive.
//   x* = (0.25, 1.25, 1.5),  P x* + q = (-1.5, -1.5, -3).
// Multipliers (P x + q + A'y = 0): row 1 (equality) y1 = 1.5; row 2 (x3 at its upper
// bound) y2 = 1.5 >= 0; row 3 inactive, y3 = 0.
// Objective without the constant: 1/2 x'Px + q'x = -10.625; with it (r = 14):
// 3.375 = 0.75^2 + 0.75^2 + 1.5^2.
#pragma once

#include "firmware/smoke/embedded_problem.h"

namespace hqpctl::firmware::smoke {

inline constexpr Scalar kHand_P[] = {S(2), S(0), S(0), S(0), S(2), S(0), S(0), S(0), S(2)};
inline constexpr Scalar kHand_q[] = {S(-2), S(-4), S(-6)};
inline constexpr Scalar kHand_A[] = {S(1), S(1), S(1), S(0), S(0), S(1), S(1), S(0), S(0)};
inline constexpr Scalar kHand_l[] = {S(3), S(-1e20), S(0)};
inline constexpr Scalar kHand_u[] = {S(3), S(1.5), S(1e20)};
inline constexpr EmbeddedProblem kHand = {
    "hand (eq + ineq)", 3, 3, kHand_P, kHand_q, kHand_A, kHand_l, kHand_u, 14.0, 3.375};
inline constexpr double kHandX[] = {0.25, 1.25, 1.5};
inline constexpr double kHandY[] = {1.5, 1.5, 0.0};

}  // namespace hqpctl::firmware::smoke
