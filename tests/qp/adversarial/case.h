#pragma once
// One adversarial QP case: the data (minimize 1/2 x'Px + q'x s.t. l <= A x <= u, row-major,
// leading dimension n) and what the generator knows about it by construction (the ground
// truth and the certificates behind it). Host test code: std::vector is fine here.
//
// Nothing in this folder's generator or oracle includes core/qp or core/linalg: the
// campaign judges that code, so it shares none of it (kInf below restates the documented
// convention "a bound with |value| >= 1e20 is infinite").
#include <cstdint>
#include <string>
#include <vector>

namespace hqpctl::qp_adv {

inline constexpr double kInf = 1e20;

inline bool lower_finite(double l) { return l > -kInf; }
inline bool upper_finite(double u) { return u < kInf; }

enum class Family : int {
  kIllConditioned = 1,  ///< definite P, eigenvalues down to 1e-13 relative; the issue's case
  kLpSemidefinite = 2,  ///< LPs and semidefinite QPs, box-bounded, near-duplicate equalities
  kInfeasible = 3,      ///< infeasible by 1e-4..1e-3 relative, barely feasible, unknown truth
  kScaling = 4,         ///< variables scaled 10^+-11, rows 1e-83 and 1e+-150
  kUnbounded = 5,       ///< unbounded by construction; definite with tiny eigenvalues (bounded)
  kNonconvex = 6,       ///< indefinite but convex on the equalities; truly nonconvex
  kDegenerateLp = 7,    ///< Klee-Minty, Beale, degenerate vertices
  kInvalidInput = 8,    ///< NaN / Inf, l > u, sizes over capacity, null pointers
  kWarmStart = 9,       ///< drifting sequences with garbage warm starts
};
inline constexpr int kFamilyCount = 9;
const char* family_name(Family f);
bool family_from_string(const std::string& s, Family* out);  // "1".."9" or a name

/// What is true of the problem, independently of any solver.
enum class Truth : int {
  kOptimal = 0,     ///< feasible and bounded below (convex on its feasible set): a minimizer exists
  kInfeasible = 1,  ///< no x with l <= A x <= u (a Farkas vector is known)
  kUnbounded = 2,   ///< convex, feasible, objective -> -inf along a known direction
  kNonconvex = 3,   ///< the reduced Hessian on the equalities' null space has a clearly
                    ///< negative eigenvalue (direction known)
  kInvalidInput = 4,
  kUnknown = 5,  ///< feasibility unknown to the generator: the feasibility oracle decides
};
const char* truth_name(Truth t);

/// Garbage warm-start action taken before a solve (family 9). Only legal API sequences.
enum class WarmAction : int {
  kNone = 0,
  kSetWorkingSet = 1,    ///< set_working_set(random states, m)
  kFromPointNaN = 2,     ///< set_working_set_from_point(view, NaN x, tol)
  kFromPointHuge = 3,    ///< ... x = +-1e300
  kFromPointRandom = 4,  ///< ... a random x, tol up to 1e300 (every row "near" a bound)
  kReset = 5,            ///< reset(): the next solve is cold
};

struct Case {
  Family family = Family::kIllConditioned;
  std::string variant;
  std::uint64_t seed = 0;  ///< the case's own seed (see rng.h case_seed)
  long index = 0;          ///< case index within its family in the run
  int n = 0;
  int m = 0;
  std::vector<double> P, q, A, l, u;  ///< P n*n, A m*n row-major (ld = n)
  Truth truth = Truth::kUnknown;
  // Certificates known by construction (empty when not known):
  std::vector<double> x0;            ///< a feasible point (verified to 1e-12 relative)
  std::vector<double> xstar, ystar;  ///< a KKT point (optimal cases)
  std::vector<double> farkas;        ///< m entries (infeasible cases)
  std::vector<double> direction;     ///< n entries (unbounded / nonconvex cases)
  bool large = false;                ///< needs the large-capacity solver

  // Invalid-input cases: what the solver is given may differ from the data's sizes.
  struct View {
    static constexpr int kData = -1000000;  ///< use Case::n, Case::m
    int n = kData, m = kData;               ///< sizes given to the solver (zero / negative on purpose)
    bool null_P = false, null_q = false, null_A = false, null_l = false, null_u = false;
    bool over_capacity = false;  ///< sizes exceed the (small) solver's capacity on purpose
  } view;

  // Warm-start sequences (family 9): step within the sequence and how it is solved.
  int step = -1;                 ///< -1: not part of a sequence
  bool matrices_changed = true;  ///< P or A differ from the previous step (kChanged needed)
  bool pass_unchanged = false;   ///< solve with Matrices::kUnchanged (only if !matrices_changed)
  WarmAction action = WarmAction::kNone;
  std::vector<std::uint8_t> ws;  ///< m states (0..3 as qp::ActiveState) for kSetWorkingSet
  std::vector<double> ws_x;      ///< n entries for kFromPoint*
  double ws_tol = 0.0;
};

}  // namespace hqpctl::qp_adv
