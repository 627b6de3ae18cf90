// The x86-64 host's two copies of the QP algorithm (baseline and AVX2, core/qp/
// solver_core_avx2.cpp) must compute the same bits: same status, iterations, x, y, active set,
// objective and KKT residuals, cold and warm, double and float, on the random family and on
// all 29 Maros-Meszaros problems. The reference is the baseline copy (itself checked against
// KKT certificates and published optima by the other tests). Where the AVX2 copy does not
// exist (other targets, unoptimized builds) or the CPU lacks AVX2, both runs take the
// baseline copy and the comparison holds trivially; the SimdCopyInUse test says which.
#include <cstdio>
#include <cstring>

#include "core/qp/qp_solver.h"
#include "mm_json.h"
#include "random_qp.h"

// CppUTest last: its leak-detector macros must not see library headers.
#include <CppUTest/TestHarness.h>

namespace {

using hqpctl::qp::Matrices;

template <typename T, int N, int M>
struct Snapshot {
  hqpctl::qp::Status status{};
  int iterations = 0;
  int prox = 0;
  T objective = T(0);
  hqpctl::qp::KktResiduals<T> kkt{};
  T x[N];
  T y[M];
  hqpctl::qp::ActiveState active[M];
  void take(const hqpctl::qp::Solver<T, N, M>& s) {
    const auto r = s.result();
    status = r.status;
    iterations = r.iterations;
    prox = r.prox_iterations;
    objective = r.objective;
    kkt = r.kkt;
    std::memset(x, 0, sizeof x);
    std::memset(y, 0, sizeof y);
    std::memset(active, 0, sizeof active);
    std::memcpy(x, r.x, sizeof(T) * static_cast<size_t>(r.n));
    std::memcpy(y, r.y, sizeof(T) * static_cast<size_t>(r.m));
    std::memcpy(active, r.active, sizeof(hqpctl::qp::ActiveState) * static_cast<size_t>(r.m));
  }
  bool same_bits(const Snapshot& o) const {
    return status == o.status && iterations == o.iterations && prox == o.prox &&
           std::memcmp(&objective, &o.objective, sizeof objective) == 0 && std::memcmp(&kkt, &o.kkt, sizeof kkt) == 0 &&
           std::memcmp(x, o.x, sizeof x) == 0 && std::memcmp(y, o.y, sizeof y) == 0 &&
           std::memcmp(active, o.active, sizeof active) == 0;
  }
};

// Solves one cold problem and a warm drifting sequence (kUnchanged and kChanged) with the
// given copy; writes one snapshot per solve.
template <typename T, int N, int M>
int run_family(std::uint64_t seed, int n, int mi, int me, bool simd, Snapshot<T, N, M>* out) {
  static hqpctl::test::RandomQp<N, M> gen;
  static hqpctl::qp::Problem<T, N, M> prob;
  static hqpctl::qp::Solver<T, N, M> solver;
  hqpctl::qp::set_host_simd(simd);
  gen.generate(seed, n, mi, me);
  gen.write(prob, 0);
  solver.reset();
  int k = 0;
  solver.solve(prob);
  out[k++].take(solver);
  for (int s = 1; s <= 12; ++s) {
    gen.write(prob, 40 * s, false);
    solver.solve(prob, s % 3 == 0 ? Matrices::kChanged : Matrices::kUnchanged);
    out[k++].take(solver);
  }
  hqpctl::qp::set_host_simd(true);
  return k;
}

template <typename T, int N, int M>
void compare_family(int n, int mi, int me, int problems) {
  static Snapshot<T, N, M> a[13], b[13];
  int solves = 0;
  for (int p = 0; p < problems; ++p) {
    const std::uint64_t seed = 77000 + static_cast<std::uint64_t>(p);
    const int ka = run_family<T, N, M>(seed, n, mi, me, false, a);
    const int kb = run_family<T, N, M>(seed, n, mi, me, true, b);
    CHECK_EQUAL(ka, kb);
    for (int i = 0; i < ka; ++i) {
      if (!a[i].same_bits(b[i])) {
        char msg[160];
        std::snprintf(msg, sizeof msg, "seed %llu solve %d: baseline and AVX2 copies differ",
                      static_cast<unsigned long long>(seed), i);
        FAIL(msg);
      }
      ++solves;
    }
  }
  CHECK_EQUAL(problems * 13, solves);
}

}  // namespace

TEST_GROUP(HostSimd){};

TEST(HostSimd, SimdCopyInUse) {
  // Informational pin: on an optimized x86-64 GCC build on an AVX2 machine the AVX2 copy must
  // be the one in use (otherwise the comparisons below compare the baseline with itself).
  hqpctl::qp::set_host_simd(true);
  const bool active = hqpctl::qp::host_simd_active();
#if HQPCTL_QP_HOST_SIMD
  CHECK_EQUAL(__builtin_cpu_supports("avx2") != 0, active);
#else
  CHECK_FALSE(active);
#endif
  hqpctl::qp::set_host_simd(false);
  CHECK_FALSE(hqpctl::qp::host_simd_active());
  hqpctl::qp::set_host_simd(true);
  std::printf("\n[host SIMD copy in use: %s]\n", active ? "AVX2" : "no (baseline only)");
}

TEST(HostSimd, RandomDoubleSmall) { compare_family<double, 12, 30>(12, 24, 6, 120); }
TEST(HostSimd, RandomDoubleMedium) { compare_family<double, 30, 66>(30, 60, 6, 60); }
TEST(HostSimd, RandomDoubleLarge) { compare_family<double, 60, 132>(60, 120, 12, 15); }
TEST(HostSimd, RandomFloatSmall) { compare_family<float, 12, 30>(12, 24, 6, 120); }
TEST(HostSimd, RandomFloatMedium) { compare_family<float, 30, 66>(30, 60, 6, 60); }

namespace {
constexpr int kN = 112;   // largest: DUAL3, n = 111
constexpr int kM = 1024;  // largest: KSIP, m = 1021
hqpctl::qp::Problem<double, kN, kM> g_p;
hqpctl::qp::Solver<double, kN, kM> g_s;
Snapshot<double, kN, kM> g_a, g_b;

void compare_mm(const char* name) {
  CHECK_TRUE_TEXT(hqpctl::test::load_mm(HQPCTL_MM_DIR, name, g_p).ok, name);
  for (int copy = 0; copy < 2; ++copy) {
    hqpctl::qp::set_host_simd(copy == 1);
    g_s.reset();
    g_s.solve(g_p);
    (copy == 0 ? g_a : g_b).take(g_s);
  }
  hqpctl::qp::set_host_simd(true);
  CHECK_TRUE_TEXT(g_a.status == hqpctl::qp::Status::kOptimal, name);
  CHECK_TRUE_TEXT(g_a.same_bits(g_b), name);
}
}  // namespace

TEST(HostSimd, MarosMeszaros) {
  const char* names[] = {"CVXQP1_S", "DUAL1",    "DUAL2", "DUAL3", "DUAL4",   "DUALC1",   "DUALC2",  "DUALC5",
                         "DUALC8",   "GENHS28",  "HS118", "HS21",  "HS268",   "HS35",     "HS35MOD", "HS51",
                         "HS52",     "HS53",     "HS76",  "KSIP",  "LOTSCHD", "QADLITTL", "QAFIRO",  "QPCBLEND",
                         "QPTEST",   "QSHARE2B", "S268",  "TAME",  "ZECEVIC2"};
  int done = 0;
  for (const char* nm : names) {
    compare_mm(nm);
    ++done;
  }
  CHECK_EQUAL(29, done);
}
