// The rank-revealing LQ against Eigen's SVD (independent): rank, orthonormal null-space basis,
// minimum-norm least squares and its residual, on random matrices of known rank including
// duplicate rows, zero rows and wide/tall shapes.
#include <Eigen/Dense>
#include <random>
#include <vector>

#include "core/hqp/rank_revealing_lq.h"

// CppUTest last: its leak-detector macros redefine new/malloc.
#include <CppUTest/TestHarness.h>

using hqpctl::hqp::lq_apply_q_right;
using hqpctl::hqp::lq_factorize;
using hqpctl::hqp::lq_least_squares;
using hqpctl::hqp::LqFactor;

namespace {

Eigen::MatrixXd random_rank(std::mt19937& rng, int m, int k, int r) {
  std::normal_distribution<double> N(0.0, 1.0);
  Eigen::MatrixXd A(m, r), B(r, k);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < r; ++j) A(i, j) = N(rng);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < k; ++j) B(i, j) = N(rng);
  return A * B;
}

struct Check {
  int rank;
  double null_residual;   // |M N|_max
  double orthonormality;  // |Q'Q - I|_max
  double ls_error;        // |z - z_svd|_max
  double res_error;       // |res - res_svd|
};

Check run_lq(const Eigen::MatrixXd& Md, const Eigen::VectorXd& rhs) {
  const int m = static_cast<int>(Md.rows());
  const int k = static_cast<int>(Md.cols());
  const int ld = k;
  std::vector<double> M(m * ld), scale(m), tau(k + 1), work(m * (k + 1) + m + 1), y(k + 1);
  std::vector<int> perm(m);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < k; ++j) M[i * ld + j] = Md(i, j);
    scale[i] = Md.row(i).norm();
  }
  const LqFactor<double> f = lq_factorize(M.data(), m, k, ld, scale.data(), 1e-9, tau.data(), perm.data(), work.data());
  // Q explicitly: I * Q
  std::vector<double> Q(k * k, 0.0);
  for (int i = 0; i < k; ++i) Q[i * k + i] = 1.0;
  lq_apply_q_right(M.data(), ld, tau.data(), f, Q.data(), k, k);
  Eigen::MatrixXd Qe(k, k);
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) Qe(i, j) = Q[i * k + j];
  Check c{};
  c.rank = f.rank;
  c.orthonormality = (Qe.transpose() * Qe - Eigen::MatrixXd::Identity(k, k)).cwiseAbs().maxCoeff();
  c.null_residual = k - f.rank > 0 ? (Md * Qe.rightCols(k - f.rank)).cwiseAbs().maxCoeff() : 0.0;
  const double res = lq_least_squares(M.data(), ld, perm.data(), f, rhs.data(), y.data(), work.data());
  Eigen::VectorXd z = Eigen::VectorXd::Zero(k);
  for (int i = 0; i < f.rank; ++i) z += Qe.col(i) * y[i];
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Md, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(1e-9);
  const Eigen::VectorXd zs = svd.solve(rhs);
  c.ls_error = (z - zs).cwiseAbs().maxCoeff();
  c.res_error = std::fabs(res - (Md * zs - rhs).squaredNorm());
  return c;
}

}  // namespace

TEST_GROUP(RankRevealingLq){};

TEST(RankRevealingLq, RandomKnownRankAgainstSvd) {
  std::mt19937 rng(7);
  std::normal_distribution<double> N(0.0, 1.0);
  int cases = 0;
  for (int m = 1; m <= 12; ++m) {
    for (int k = 1; k <= 12; k += 2) {
      for (int r = 0; r <= std::min(m, k); ++r) {
        Eigen::MatrixXd M = r > 0 ? random_rank(rng, m, k, r) : Eigen::MatrixXd::Zero(m, k);
        Eigen::VectorXd rhs(m);
        for (int i = 0; i < m; ++i) rhs(i) = N(rng);
        const Check c = run_lq(M, rhs);
        LONGS_EQUAL(r, c.rank);
        CHECK(c.orthonormality < 1e-13);
        CHECK(c.null_residual < 1e-11 * (1.0 + M.norm()));
        CHECK(c.ls_error < 1e-8 * (1.0 + rhs.norm()));
        CHECK(c.res_error < 1e-9 * (1.0 + rhs.squaredNorm()));
        ++cases;
      }
    }
  }
  CHECK(cases > 300);
}

TEST(RankRevealingLq, DuplicateAndZeroRows) {
  Eigen::MatrixXd M(4, 3);
  M << 1, 2, 3,  //
      1, 2, 3,   // duplicate
      0, 0, 0,   // zero row
      2, 4, 6.;  // scaled duplicate
  Eigen::VectorXd rhs(4);
  rhs << 1, 3, 5, 2;  // conflicting duplicates
  const Check c = run_lq(M, rhs);
  LONGS_EQUAL(1, c.rank);
  CHECK(c.null_residual < 1e-14);
  CHECK(c.ls_error < 1e-12);
  // worked out: a z = s with a = (1,2,3); rows give s = 1, 3, 2s = 2 -> min (s-1)^2 + (s-3)^2
  // + (2s-2)^2 -> s = 8/6; residual = (1/3)^2 + (5/3)^2 + (2/3)^2 + 25 (zero row, rhs 5)
  DOUBLES_EQUAL(1.0 / 9 + 25.0 / 9 + 4.0 / 9 + 25.0,
                (M * Eigen::VectorXd(M.row(0).transpose() * (4.0 / 3.0) / 14.0) - rhs).squaredNorm(), 1e-12);
  CHECK(c.res_error < 1e-12);
}

TEST(RankRevealingLq, ScaleInvariantRankDecision) {
  // Rows of very different magnitude (units) are all independent: the test is relative per row.
  Eigen::MatrixXd M(3, 4);
  M << 1e-8, 0, 0, 0,  //
      0, 1e6, 0, 0,    //
      0, 0, 1, 1;
  Eigen::VectorXd rhs(3);
  rhs << 1e-8, 1e6, 2;
  const Check c = run_lq(M, rhs);
  LONGS_EQUAL(3, c.rank);
  CHECK(c.res_error < 1e-9);
}
