// The adversarial QP campaign in CI (README.md). Two groups:
// - AdversarialHarness: the harness's own honesty, independent of core/qp: generation is
//   deterministic, every generated ground truth verifies, the oracle rejects wrong answers
//   and wrong certificates, the feasibility oracle agrees with the construction, the
//   generated Hessians have the curvature they claim, dumps round-trip.
// - QpCampaign: 10,800 cases (1,200 per family, fixed seed) through core/qp with the table
//   printed. It fails on any wrong status (wrong-optimal, false-infeasible/unbounded/
//   nonconvex, missing or invalid certificate), crash-or-NaN or over-iteration-bound verdict
//   and on the harness's own checks; HQPCTL_QP_CAMPAIGN_STRICT=ON adds the agreement target
//   (>= 99.9% agree), which core/qp does not meet (kInaccurate and kMaxIterations cases); at the
//   full CI size each family must keep its measured agreement (floors in CiCampaign).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "campaign.h"
#include "dump.h"
#include "gen_common.h"
#include "generator.h"
#include "judge.h"
#include "oracle.h"

// CppUTest last: its leak-detector macros must not see library headers.
#include <CppUTest/TestHarness.h>

namespace {

using namespace hqpctl::qp_adv;

constexpr std::uint64_t kSeed = 1;
// Sanitizer builds run the harness checks on a quarter of the cases (-O1 + ASan is ~10x slower).
constexpr long kDiv = HQPCTL_QP_CAMPAIGN_CI_CASES < 1200 ? 4 : 1;

bool same(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

/// Cases of a family (family 9: its sequences' steps), indices [0, count).
std::vector<Case> cases_of(Family f, long count) {
  std::vector<Case> out;
  if (f == Family::kWarmStart) {
    for (long s = 0; static_cast<long>(out.size()) < count; ++s) {
      for (Case& c : generate_sequence(kSeed, s)) out.push_back(std::move(c));
    }
    return out;
  }
  for (long i = 0; i < count; ++i) out.push_back(generate_case(f, kSeed, i));
  return out;
}

std::vector<LD> hessian(const Case& c) { return std::vector<LD>(c.P.begin(), c.P.end()); }

LD max_abs(const std::vector<LD>& v) {
  LD m = 0;
  for (LD x : v) m = std::fmax(m, std::fabs(x));
  return m;
}

}  // namespace

TEST_GROUP(AdversarialHarness){};

TEST(AdversarialHarness, GenerationIsDeterministic) {
  for (int f = 1; f <= kFamilyCount; ++f) {
    for (long i = 0; i < 20; ++i) {
      const Case a = generate_case(static_cast<Family>(f), kSeed, i);
      const Case b = generate_case(static_cast<Family>(f), kSeed, i);
      CHECK_TRUE(same(a.P, b.P) && same(a.q, b.q) && same(a.A, b.A) && same(a.l, b.l) && same(a.u, b.u));
      CHECK_EQUAL(a.variant, b.variant);
    }
  }
}

// Every ground truth the generator claims is verified by the oracle (KKT point, feasible
// point, Farkas vector, direction), and every variant of every family occurs.
TEST(AdversarialHarness, EveryGroundTruthVerifies) {
  long verified = 0;
  for (int f = 1; f <= kFamilyCount; ++f) {
    for (const Case& c : cases_of(static_cast<Family>(f), 150 / kDiv)) {
      if (c.truth == Truth::kInvalidInput) continue;
      const ProblemRef p = ref_of(c);
      const Equilibration eq = equilibrate(p);
      std::string why;
      std::vector<double> y;
      const Truth t = resolve_truth(c, p, eq, &why, &y);
      if (t == Truth::kUnknown) {
        std::printf("\nunverified truth: %s/%s index %ld: %s\n", family_name(c.family), c.variant.c_str(), c.index,
                    why.c_str());
      }
      CHECK_TRUE(t != Truth::kUnknown);
      ++verified;
    }
  }
  CHECK_TRUE(verified > 1100 / kDiv);
}

// The KKT oracle rejects answers that are wrong: x* moved by 1e-6 relative along a random
// direction (definite P), and y* with one significant inequality multiplier's sign flipped.
TEST(AdversarialHarness, OracleRejectsWrongAnswers) {
  long moved = 0, flipped = 0;
  for (int f : {1, 2, 7}) {
    for (const Case& c : cases_of(static_cast<Family>(f), 150 / kDiv)) {
      if (c.xstar.empty()) continue;
      const ProblemRef p = ref_of(c);
      const Equilibration eq = equilibrate(p);
      const Tolerances tol = tolerances(c.n, c.m);
      CHECK_TRUE(kkt_failure(kkt_measures(p, eq, c.xstar.data(), c.ystar.data()), tol) == nullptr);
      if (f == 1) {
        std::vector<double> x = c.xstar;
        Rng rng(c.seed);
        for (double& v : x) v += 1e-6 * (std::fabs(v) + 1) * rng.normal();
        CHECK_TRUE(kkt_failure(kkt_measures(p, eq, x.data(), c.ystar.data()), tol) != nullptr);
        ++moved;
      }
      for (int i = 0; i < c.m; ++i) {
        if (c.l[i] == c.u[i] || std::fabs(c.ystar[i]) < 1e-2) continue;
        std::vector<double> y = c.ystar;
        y[i] = -y[i];
        CHECK_TRUE(kkt_failure(kkt_measures(p, eq, c.xstar.data(), y.data()), tol) != nullptr);
        ++flipped;
        break;
      }
    }
  }
  CHECK_TRUE(moved > 100 / kDiv);
  CHECK_TRUE(flipped > 200 / kDiv);
}

// The certificate checks accept the generator's certificates and reject altered ones.
TEST(AdversarialHarness, CertificateChecksRejectWrongVectors) {
  long farkas = 0, unbounded = 0, nonconvex = 0;
  for (int f : {3, 5, 6}) {
    for (const Case& c : cases_of(static_cast<Family>(f), 200 / kDiv)) {
      const ProblemRef p = ref_of(c);
      const Equilibration eq = equilibrate(p);
      const LD tol = tolerances(c.n, c.m).certificate;
      if (c.truth == Truth::kInfeasible) {
        CHECK_TRUE(check_farkas(p, eq, c.farkas.data(), tol).ok);
        std::vector<double> y = c.farkas;
        for (double& v : y) v = -v;
        CHECK_FALSE(check_farkas(p, eq, y.data(), tol).ok);  // wrong signs / positive gap
        y = c.farkas;
        for (double& v : y) {
          if (v != 0) {
            v *= 1.01;  // breaks A'y = 0 at 1e-2 relative
            break;
          }
        }
        CHECK_FALSE(check_farkas(p, eq, y.data(), tol).ok);
        CHECK_FALSE(check_farkas(p, eq, nullptr, tol).ok);
        ++farkas;
      }
      if (c.truth == Truth::kUnbounded) {
        CHECK_TRUE(check_unbounded(p, eq, c.direction.data(), tol).ok);
        std::vector<double> d = c.direction;
        for (double& v : d) v = -v;
        CHECK_FALSE(check_unbounded(p, eq, d.data(), tol).ok);  // ascent direction
        ++unbounded;
      }
      if (c.truth == Truth::kNonconvex) {
        CHECK_TRUE(check_nonconvex(p, eq, c.direction.data(), nullptr, tol).ok);
        // Every row in the working set: a generic d is not in their null space.
        std::vector<std::uint8_t> all(static_cast<size_t>(c.m), 1);
        bool has_ineq = false;
        for (int i = 0; i < c.m; ++i) has_ineq = has_ineq || c.l[i] != c.u[i];
        if (has_ineq) CHECK_FALSE(check_nonconvex(p, eq, c.direction.data(), all.data(), tol).ok);
        ++nonconvex;
      }
    }
  }
  CHECK_TRUE(farkas > 50 / kDiv && unbounded > 40 / kDiv && nonconvex > 40 / kDiv);
}

// The phase-1 simplex decides the generator's small cases the way they were built. It may
// say "undecided" (near-dependent rows leave its point a few 1e-12 off), never the opposite
// of the construction.
TEST(AdversarialHarness, FeasibilityOracleAgreesWithConstruction) {
  long feasible = 0, infeasible = 0, undecided = 0;
  for (int f : {1, 2, 3, 7}) {
    for (const Case& c : cases_of(static_cast<Family>(f), (f == 3 ? 1500 : 300) / kDiv)) {
      if (c.n > 12 || c.m > 30 || c.truth == Truth::kUnknown) continue;
      const ProblemRef p = ref_of(c);
      const Feasibility r = decide_feasibility(p, equilibrate(p));
      if (r.kind == Feasibility::Kind::kUndecided) {
        ++undecided;
        continue;
      }
      if (c.truth == Truth::kInfeasible) {
        CHECK_TRUE(r.kind == Feasibility::Kind::kInfeasible);
        ++infeasible;
      } else {
        CHECK_TRUE(r.kind == Feasibility::Kind::kFeasible);
        ++feasible;
      }
    }
  }
  std::printf("\nfeasibility oracle: %ld feasible, %ld infeasible, %ld undecided\n", feasible, infeasible, undecided);
  CHECK_TRUE(feasible > 100 / kDiv && infeasible > 40 / kDiv);
  CHECK_TRUE(undecided * 20 < feasible + infeasible);  // decides >= 95%
}

// Hessians: definite where claimed definite, PSD to rounding where semidefinite, and for
// family 6 the curvature on the equalities' null space (P + mu A_eq'A_eq, Finsler).
TEST(AdversarialHarness, GeneratedHessiansHaveTheClaimedCurvature) {
  {  // the eigenvalue routine itself, on a known spectrum
    Rng rng(7);
    const LdMat Q = random_orthogonal(9, rng);
    const std::vector<LD> lam = {-3, -1e-3L, 0, 1e-9L, 0.5, 1, 2, 4, 8};
    const std::vector<double> P = from_spectrum(Q, lam);
    const std::vector<LD> ev = symmetric_eigenvalues(std::vector<LD>(P.begin(), P.end()), 9);
    for (int k = 0; k < 9; ++k) CHECK_TRUE(std::fabs(ev[k] - lam[k]) < 1e-14L);
  }
  long checked = 0;
  for (int f : {1, 2, 5, 6}) {
    for (const Case& c : cases_of(static_cast<Family>(f), 120 / kDiv)) {
      if (c.n > 40) continue;
      const std::vector<LD> P = hessian(c);
      const LD pmax = max_abs(P);
      const LD round = 64 * c.n * std::ldexp(LD(1), -53) * pmax;
      const bool has_eq_null = f == 6 && c.variant.find("_on_eq") != std::string::npos;
      if (!has_eq_null) {
        const LD lmin = symmetric_eigenvalues(P, c.n).front();
        if (f == 1 || c.variant == "definite_tiny_eig_recession") CHECK_TRUE(lmin > 0);
        if (c.truth == Truth::kNonconvex) CHECK_TRUE(lmin < -1e-6L * pmax);
        if (f == 2 || c.truth == Truth::kUnbounded) CHECK_TRUE(lmin >= -round);
        ++checked;
        continue;
      }
      std::vector<LD> M = P;
      LD amax = 0;
      for (int i = 0; i < c.m; ++i) {
        if (c.l[i] != c.u[i]) continue;
        for (int j = 0; j < c.n; ++j)
          amax = std::fmax(amax, std::fabs(static_cast<LD>(c.A[static_cast<size_t>(i) * c.n + j])));
      }
      const LD mu = 1e8L * pmax / (amax * amax);
      for (int i = 0; i < c.m; ++i) {
        if (c.l[i] != c.u[i]) continue;
        const double* a = c.A.data() + static_cast<size_t>(i) * c.n;
        for (int j = 0; j < c.n; ++j) {
          for (int k = 0; k < c.n; ++k) M[static_cast<size_t>(j) * c.n + k] += mu * a[j] * a[k];
        }
      }
      const LD lmin = symmetric_eigenvalues(M, c.n).front();
      // The same curvature from the null-space basis (the judge's second-order test).
      const LD zmin = reduced_hessian_min_eigenvalue(ref_of(c), nullptr);
      if (c.variant == "indefinite_convex_on_eq") CHECK_TRUE(lmin > 0 && zmin > 0);
      if (c.variant == "indefinite_lp_on_eq") CHECK_TRUE(lmin > -1e-9L * max_abs(M) && std::fabs(zmin) < 1e-12L);
      if (c.truth == Truth::kNonconvex) CHECK_TRUE(lmin < -1e-6L * pmax && zmin < -1e-6L);
      ++checked;
    }
  }
  CHECK_TRUE(checked > 400 / kDiv);
}

TEST(AdversarialHarness, JsonDumpRoundTrips) {
  for (int f = 1; f <= kFamilyCount; ++f) {
    const Case c = cases_of(static_cast<Family>(f), 3)[2];
    const nlohmann::json j = nlohmann::json::parse(case_json(c, Outcome{}, kSeed), nullptr, false);
    CHECK_FALSE(j.is_discarded());
    CHECK_EQUAL(static_cast<size_t>(c.n), j["q"].size());
    for (int i = 0; i < c.n; ++i) {
      if (std::isfinite(c.q[i])) CHECK_TRUE(j["q"][static_cast<size_t>(i)].get<double>() == c.q[i]);
      for (int k = 0; k < c.n; ++k) {
        const double v = c.P[static_cast<size_t>(i) * c.n + k];
        if (std::isfinite(v)) CHECK_TRUE(j["P"][static_cast<size_t>(i)][static_cast<size_t>(k)].get<double>() == v);
      }
    }
    for (int r = 0; c.m > 0 && r < c.m; ++r) {
      const double l =
          j["l"][static_cast<size_t>(r)].is_null() ? std::nan("") : j["l"][static_cast<size_t>(r)].get<double>();
      if (lower_finite(c.l[r]))
        CHECK_TRUE(l == c.l[r]);
      else if (!std::isnan(c.l[r]))
        CHECK_TRUE(l <= -kInf);
      for (int k = 0; k < c.n; ++k) {
        const double v = c.A[static_cast<size_t>(r) * c.n + k];
        if (std::isfinite(v)) CHECK_TRUE(j["A"][static_cast<size_t>(r)][static_cast<size_t>(k)].get<double>() == v);
      }
    }
  }
}

TEST_GROUP(QpCampaign){};

TEST(QpCampaign, CiCampaign) {
  CampaignOptions opt;
  opt.seed = kSeed;
  opt.cases_per_family = HQPCTL_QP_CAMPAIGN_CI_CASES;
  const CampaignResult r = run_campaign(opt);
  std::printf("\nqp campaign (seed %llu, %ld cases per family, %.1f s):\n%s\n%s",
              static_cast<unsigned long long>(opt.seed), opt.cases_per_family, r.seconds, r.tally.table(false).c_str(),
              smallest_report(r).c_str());
  CHECK_TRUE(r.tally.cases() >= 9 * opt.cases_per_family);
  LONGS_EQUAL(0, r.tally.total(Verdict::kNoTruth));  // the harness's own truth always verifies
  // Every status is a promise: none of these may occur, strict or not.
  LONGS_EQUAL(0, r.tally.total(Verdict::kWrongOptimal));
  LONGS_EQUAL(0, r.tally.total(Verdict::kFalseInfeasible));
  LONGS_EQUAL(0, r.tally.total(Verdict::kFalseUnbounded));
  LONGS_EQUAL(0, r.tally.total(Verdict::kFalseNonconvex));
  LONGS_EQUAL(0, r.tally.total(Verdict::kMissingCertificate));
  LONGS_EQUAL(0, r.tally.total(Verdict::kInvalidCertificate));
  LONGS_EQUAL(0, r.tally.total(Verdict::kCrashOrNaN));
  LONGS_EQUAL(0, r.tally.total(Verdict::kOverIterationBound));
  // What core/qp achieves on the CI set (1,200 cases per family, seed 1), as per-family floors
  // a little below the measured agreement (README "Measured against core/qp"): a regression of
  // a family's statuses fails here. Only at the full CI size (the sanitizer build's 150 cases
  // per family are too few for percentages at this resolution).
  if (opt.cases_per_family >= 1200) {
    // family 1..9: ill_conditioned, lp_semidefinite, infeasible, scaling, unbounded, nonconvex,
    // degenerate_lp, invalid_input, warm_start (measured: 100, 99.33, 99.92, 98.42, 99.50,
    // 99.42, 100, 100, 100 %; all 99.62 %)
    constexpr double kMinAgree[9] = {100.0, 99.0, 99.5, 98.0, 99.0, 99.0, 99.5, 100.0, 100.0};
    for (const auto& [family, row] : r.tally.family) {
      long cases = 0;
      for (long v : row) cases += v;
      const double agree =
          100.0 * static_cast<double>(row[static_cast<int>(Verdict::kAgree)]) / static_cast<double>(cases);
      if (family >= 1 && family <= 9 && agree < kMinAgree[family - 1]) {
        std::printf("family %d: agree %.2f%% below its floor %.2f%%\n", family, agree, kMinAgree[family - 1]);
        FAIL("a family's agreement fell below its floor");
      }
    }
    CHECK_TRUE(static_cast<double>(r.tally.total(Verdict::kAgree)) >= 0.995 * static_cast<double>(r.tally.cases()));
  }
#if HQPCTL_QP_CAMPAIGN_STRICT
  CHECK_TRUE(static_cast<double>(r.tally.total(Verdict::kAgree)) >= 0.999 * static_cast<double>(r.tally.cases()));
#endif
}
