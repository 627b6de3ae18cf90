#pragma once
// Independent references for the lexicographic optimum, built in the test (heap, Eigen
// dynamic, no code shared with core/hqp):
//  - brute_force_hqp: per level, enumerates every state of every inequality row (inside / at
//    or beyond its lower bound / upper bound), solves each equality-constrained least-squares
//    problem with an SVD, keeps the best consistent one. Independent of any QP solver; tiny
//    stacks only (3^rows combinations).
//  - equality_constrained_ls: min |G x - h| s.t. E x = f (SVD null space), used above and for
//    equality-only references.
#include <Eigen/Dense>
#include <vector>

#include "dense_stack.h"

namespace hqpctl::test {

struct ReferenceResult {
  bool ok = false;
  Eigen::VectorXd x;       // final point
  std::vector<double> v2;  // per level optimal |v|^2
  std::vector<double> w2;  // per level optimal |w|^2
};

/// x minimizing |G x - h|^2 subject to E x = f (minimum norm among minimizers). Returns false
/// if E x = f is inconsistent beyond tol (relative).
bool equality_constrained_ls(const Eigen::MatrixXd& G, const Eigen::VectorXd& h, const Eigen::MatrixXd& E,
                             const Eigen::VectorXd& f, Eigen::VectorXd& x, double tol = 1e-10);

ReferenceResult brute_force_hqp(const DenseStack& d);

}  // namespace hqpctl::test
