#pragma once
// Runs core/qp on a case and judges the answer against the ground truth with the oracle.
// This is the only part of the campaign that includes core/qp (the system under test).
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "case.h"
#include "oracle.h"

namespace hqpctl::qp_adv {

/// Capacities of the campaign's solvers; over-capacity cases exceed the small one.
inline constexpr int kSmallN = 64, kSmallM = 160, kLargeN = 128, kLargeM = 320;

/// The documented iteration bound (options.h: max_iterations = 0 means 4 (n + m) + 50 active-set
/// steps, summed over proximal outer iterations; max_prox_iterations = 2000).
inline long iteration_bound(int n, int m) { return 4L * (n + m) + 50; }
inline constexpr int kProxIterationBound = 2000;

enum class Verdict : int {
  kAgree = 0,
  kWrongOptimal,        ///< kOptimal, but the oracle's KKT test fails
  kFalseInfeasible,     ///< kInfeasible, but a feasible point exists
  kFalseUnbounded,      ///< kUnbounded, but the objective is bounded below (or infeasible)
  kFalseNonconvex,      ///< kNonconvex, but the problem is convex on its feasible set
  kMissingCertificate,  ///< right status, ResultView::farkas / direction is nullptr
  kInvalidCertificate,  ///< right status, the certificate fails the oracle's check
  kCrashOrNaN,          ///< non-finite output, kNumericalError
  kOverIterationBound,  ///< more steps than the documented bound
  kInaccurate,          ///< kInaccurate (allowed, counted)
  kOther,               ///< anything else (see the detail: max_iterations, warm != cold, ...)
  kNoTruth,             ///< the ground truth could not be verified (harness problem; excluded)
  kCount
};
inline constexpr int kVerdictCount = static_cast<int>(Verdict::kCount);
const char* verdict_name(Verdict v);

struct Outcome {
  Verdict verdict = Verdict::kOther;
  std::string detail;
  int status = -1;  ///< qp::Status as int
  const char* status_name = "";
  Truth truth = Truth::kUnknown;  ///< after resolution (kUnknown resolved by the oracle)
  int iterations = 0, prox_iterations = 0;
  KktMeasures kkt;
  bool has_kkt = false;
  std::vector<double> x, y;  ///< the solver's answer (for dumps)
};

/// Resolves c.truth (kUnknown through the feasibility oracle) and verifies the generator's
/// certificate; kNoTruth (why set) when it does not verify. oracle_y receives the oracle's
/// Farkas vector when it decided infeasibility.
Truth resolve_truth(const Case& c, const ProblemRef& p, const Equilibration& eq, std::string* why,
                    std::vector<double>* oracle_y);

class Runner {
 public:
  Runner();
  ~Runner();
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;

  /// One cold solve on the solver whose capacity fits (the small one for over-capacity cases).
  Outcome run(const Case& c);
  /// A warm-start sequence on one solver; every step is also solved cold and compared.
  std::vector<Outcome> run_sequence(const std::vector<Case>& seq);

 private:
  struct Solvers;
  std::unique_ptr<Solvers> s_;
};

/// Verdict counts per family and per variant.
struct Tally {
  using Row = std::array<long, kVerdictCount>;
  std::map<int, Row> family;
  std::map<std::string, Row> variant;  ///< key "family/variant"
  void add(const Case& c, const Outcome& o);
  void merge(const Tally& t);
  long total(Verdict v) const;
  long cases() const;
  /// Markdown table (one row per family, a total row; per variant when by_variant).
  std::string table(bool by_variant) const;
};

}  // namespace hqpctl::qp_adv
