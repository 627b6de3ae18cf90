#pragma once
// The adversarial campaign of core/hqp through its public API: cases from adversarial_hqp.h,
// solved by the test fixture's HqpSolver<double, 40, 6, 120, 48>, checked against references
// that share no code with core/hqp or core/qp (hqp_certificate.h, reference_hqp.h).
//
// Properties checked per case (a failure is counted per property, once per case):
//   nan          x and every reported residual finite
//   heap         zero heap allocations inside solve() (tests/support/alloc_counter.h)
//   invalid      planted invalid input <=> kInvalidInput, with x = 0 and every level flagged
//   status       whole-stack kOptimal <=> every level kOptimal; otherwise the stack's status is
//                that of its first non-optimal level
//   report       reported |v|^2, |w|^2 per level = long-double recomputation at x
//   certificate  every level reported kOptimal passes its KKT certificate at x
//                (stationarity <= stationarity_tol, hqp_certificate.h)
//   hard_rows    level 0 reported kOptimal on a stack whose level 0 can be met exactly: its
//                rows hold: violation <= 1e-7 (1 + |bound| + |c||x|) (each level below may move a
//                row by its check's 10 feasibility_tolerance (1 + |bound| + |C_i xc|)), |v|^2 <=
//                1e-16 sum we (|a||x| + |b|)^2
//   brute_force  tiny well-posed stacks: every level of the optimal prefix that has freedom
//                left equals the brute force (|a - b| <= 1e-6 (1 + |v_ref|^2 + |w_ref|^2) + 1e-9
//                of the level's term sizes, for |v|^2 and for |w|^2: the split of a level's
//                optimum is only as accurate as its total; the brute force's SVDs are not
//                certified, so it is the coarser reference)
//   priority     lower levels never degrade higher ones: the stack cut to its first level, and
//                to all but its last level, solved by the same solver, gives every level of
//                both optimal prefixes the same |v|^2, |w|^2 (1e-6 (1 + |v|^2 + |w|^2) + 1e-9
//                of the level's term sizes; in the documented domain only: outside it the values are
//                ill-conditioned (1/sine amplification of near-dependent rows; rows 1e8 apart
//                in scale leave the small ones' share of x below double precision))
//
// The documented domain of the optimality claim (core/hqp/README.md): rows and variables
// within 10^±2 of each other's scale and no near-dependent rows. Cases outside it ("scaled":
// rows 10^±6, variables 10^±3, stacks 10^±8; "near-dependent") are run with every property,
// and their failures are counted apart (failures_outside): there the absolute floors of the
// tolerances (1 + |bound|, core/qp's dual_tol) and the per-row rank decision bound the
// accuracy: a level can report optimal at a certificate residual above the tolerance, and the
// accuracy properties (certificate, hard_rows, brute_force, priority) may fail. nan, heap,
// invalid, status and report hold everywhere.
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "dense_stack.h"

namespace hqpctl::test {

struct CampaignOptions {
  std::uint64_t seed = 1;  ///< first case seed; case i uses seed + i
  long cases = 10000;
  int brute_force_every = 2;  ///< compare every k-th well-posed case with the brute force
  double stationarity_tol = 1e-7;
  int print_failures = 10;  ///< failures described on stdout
  bool progress = false;    ///< a line every 100,000 cases
  /// Fault injection (qp_oracle.h): this share of the cases runs with falsified QP answers
  /// (any non-optimal status, any x) at fault_rate per QP call.
  double fault_case_share = 0.1;
  double fault_rate = 0.3;
  /// Where QPs that break core/qp's documented contract are written (empty: not written).
  std::string findings_dir;
};

enum class Property : int {
  kNan = 0,
  kHeap = 1,
  kInvalid = 2,
  kStatus = 3,
  kReport = 4,
  kCertificate = 5,
  kHardRows = 6,
  kBruteForce = 7,
  kPriority = 8,
};
constexpr int kNumProperties = 9;
const char* property_name(Property p);

struct CampaignStats {
  long cases = 0;
  long solves = 0;                             ///< including the warm-start preludes
  long failures[kNumProperties] = {};          ///< in the documented domain
  long failures_outside[kNumProperties] = {};  ///< scaled or near-dependent cases
  long failed_cases = 0;                       ///< in the domain
  long failed_cases_outside = 0;
  long outside_cases = 0;
  double worst_outside_stationarity = 0.0;  ///< certified levels of cases outside
  long invalid_cases = 0;
  long not_optimal_cases = 0;  ///< valid cases whose stack status is not kOptimal
  long quadruped_cases = 0;
  long capped_cases = 0;  ///< max_qp_iterations set
  long warm_garbage_cases = 0;
  long certified_levels = 0;
  long brute_force_cases = 0;
  long priority_cases = 0;
  long level0_hard_checked = 0;
  long fault_cases = 0;
  long faults = 0;  ///< falsified QP answers
  long qp_solves = 0;
  long qp_findings = 0;  ///< QP answers that break core/qp's contract (qp_oracle.h)
  std::vector<std::uint64_t> finding_seeds;
  long stack_status[8] = {};        ///< by hqp::Status value
  double worst_stationarity = 0.0;  ///< over certified levels
  std::uint64_t worst_stationarity_seed = 0;
  double worst_brute_force = 0.0;
  std::vector<std::uint64_t> failing_seeds;  ///< first 50
  std::vector<std::uint64_t> failing_seeds_outside;
  double seconds = 0.0;
};

CampaignStats run_campaign(const CampaignOptions& opt);

/// Re-runs one case and prints the stack, the per-level results and certificates.
void explain_case(std::uint64_t seed, std::FILE* out);

/// Writes a stack in hqp_solve's HQP file format (17 significant digits; weights included).
bool write_hqp_file(const DenseStack& d, const std::string& path);
void print_campaign(const CampaignStats& s, std::FILE* out);

}  // namespace hqpctl::test
