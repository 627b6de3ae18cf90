// The passivity controller's assembly on the humanoid, against independent references:
//  - the CoM-base coordinate change nu = T v against finite differences of the CoM position
//    and of the base orientation (core/model's center_of_mass / FK at q +- v dt), and the
//    gravity structure T^{-T} g(q) = (m g0; 0) (core/model's RNEA gravity);
//  - M_nu against the dense T^{-T} M T^{-1} (LU inverse of T built from its definition);
//  - the null-space property of the hierarchy (Table I): J_j M_nu^{-1} N_i J_i^T F = 0 for
//    every higher level j < i, with M_nu^{-1} from Eigen's LDLT of the dense M_nu, task
//    Jacobians from core/model's frame Jacobians times the dense T^{-1};
//  - redundant contacts (rank-deficient J_bal) give the same property and a reported rank.
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "core/model/dynamics.h"
#include "core/wbc/passivity/passivity_assembly.h"
#include "passivity_test_util.h"

#include <CppUTest/TestHarness.h>

using namespace hqpctl::wbc::passivity;
using namespace hqpctl::wbc::test;
namespace mdl = hqpctl::model;

namespace {

using Assembly = PassivityAssembly<double, Humanoid, 7, 2>;

constexpr int kLSole = mdl::find_frame<Humanoid>("l_sole");
constexpr int kRSole = mdl::find_frame<Humanoid>("r_sole");
constexpr int kLKnee = mdl::find_frame<Humanoid>("l_knee_pad");
constexpr int kRKnee = mdl::find_frame<Humanoid>("r_knee_pad");
constexpr int kLHand = mdl::find_frame<Humanoid>("l_hand");
constexpr int kRHand = mdl::find_frame<Humanoid>("r_hand");
constexpr int kLToe = mdl::find_frame<Humanoid>("l_sole_toe_left");
static_assert(kLSole >= 0 && kRSole >= 0 && kLKnee >= 0 && kRKnee >= 0 && kLHand >= 0 && kRHand >= 0 && kLToe >= 0);

struct Setup {
  int frames[5] = {kLSole, kRSole, kLKnee, kRKnee, kLToe};
  std::uint8_t kinds[5] = {1, 1, 2, 2, 0};  // surface, surface, normal, normal, point (redundant)
  InteractionSpec<double> inter[2];
  CartesianReference<double> inter_ref[2];
  CartesianReference<double> com_ref;
  PassivityOptions<double> opt;
  double q_post[kHN];
  CoreInput<double> in;

  explicit Setup(int num_contacts, HierarchyPreset h, const HConfig& q, const HTangent& v) {
    for (int k = 0; k < 2; ++k) {
      inter[k].frame = k == 0 ? kLHand : kRHand;
      inter[k].gains.k_lin.setConstant(200);
      inter[k].gains.d_lin.setConstant(20);
      inter[k].gains.k_ang.setConstant(20);
      inter[k].gains.d_ang.setConstant(2);
      inter_ref[k].position << 0.3, k == 0 ? 0.3 : -0.3, 1.0;
    }
    com_ref.position << 0.02, -0.01, 0.9;
    opt.com_gains.k_lin.setConstant(1000);
    opt.com_gains.d_lin.setConstant(100);
    opt.com_gains.k_ang.setConstant(300);
    opt.com_gains.d_ang.setConstant(30);
    for (int j = 0; j < kHN; ++j) q_post[j] = Humanoid::kKey_stand[7 + j] + 0.1;
    in.q = q.data();
    in.v = v.data();
    in.num_contacts = num_contacts;
    in.contact_frame = frames;
    in.contact_kind = kinds;
    in.num_interactions = 2;
    in.interactions = inter;
    in.interaction_refs = inter_ref;
    in.com_ref = &com_ref;
    in.q_posture = q_post;
    in.options = &opt;
    in.hierarchy = Hierarchy::preset(h);
  }
};

/// The rows of one task in nu coordinates, from core/model and the dense T^{-1}.
Eigen::MatrixXd task_rows(Assembly& a, const Setup& s, TaskKind kind, const HMat& Tinv) {
  Eigen::MatrixXd J(0, kHNv);
  auto append = [&J](const Eigen::MatrixXd& r) {
    Eigen::MatrixXd n(J.rows() + r.rows(), kHNv);
    n << J, r;
    J = n;
  };
  Eigen::Matrix<double, 6, kHNv> Jf;
  if (kind == TaskKind::kBalance) {
    for (int k = 0; k < s.in.num_contacts; ++k) {
      mdl::frame_jacobian(a.model(), a.data(), s.frames[k], mdl::Ref::kLocal, Jf);
      const Eigen::MatrixXd Jn = Jf * Tinv;
      if (s.kinds[k] == 0) append(Jn.topRows(3));
      if (s.kinds[k] == 1) append(Jn);
      if (s.kinds[k] == 2) append(Jn.row(2));
    }
  } else if (kind == TaskKind::kInteraction) {
    for (int k = 0; k < s.in.num_interactions; ++k) {
      mdl::frame_jacobian(a.model(), a.data(), s.inter[k].frame, mdl::Ref::kWorldAligned, Jf);
      append(Jf * Tinv);
    }
  } else if (kind == TaskKind::kCom) {
    append(Eigen::MatrixXd::Identity(6, kHNv));
  } else {
    append(Eigen::MatrixXd::Identity(kHNv, kHNv).bottomRows(kHN));
  }
  return J;
}

Eigen::MatrixXd level_rows(Assembly& a, const Setup& s, std::uint8_t tasks, const HMat& Tinv) {
  Eigen::MatrixXd J(0, kHNv);
  for (TaskKind k : {TaskKind::kBalance, TaskKind::kInteraction, TaskKind::kCom, TaskKind::kPosture}) {
    if ((tasks & task_bit(k)) == 0u) continue;
    const Eigen::MatrixXd r = task_rows(a, s, k, Tinv);
    Eigen::MatrixXd n(J.rows() + r.rows(), kHNv);
    n << J, r;
    J = n;
  }
  return J;
}

/// Checks the null-space property for every level i >= 1 and returns the worst relative residual.
double check_hierarchy(Assembly& a, const Setup& s, std::mt19937& rng) {
  const HMat Tinv = dense_tinv(a.data());
  const HMat Mnu = Tinv.transpose() * a.data().M * Tinv;
  const Eigen::LDLT<HMat> ldlt(Mnu);
  const HMat Minv = ldlt.solve(HMat::Identity());
  std::normal_distribution<double> g(0.0, 1.0);
  double worst = 0;
  const Hierarchy& h = s.in.hierarchy;
  for (int i = 1; i < h.num_levels; ++i) {
    const Eigen::MatrixXd Ji = level_rows(a, s, h.level_tasks[i], Tinv);
    Eigen::VectorXd F(Ji.rows());
    for (int r = 0; r < F.size(); ++r) F(r) = 100.0 * g(rng);
    const HTangent w = Ji.transpose() * F;
    HTangent x;
    a.project(i, w.data(), x.data());
    // Nontrivial: a level with a null space left must map some of its wrench through.
    if (a.info().null_dim[i] > 0) CHECK(x.norm() > 1e-6 * w.norm());
    // Projector: N_i N_i w = N_i w.
    HTangent xx;
    a.project(i, x.data(), xx.data());
    CHECK((xx - x).norm() <= 1e-9 * x.norm() + 1e-12);
    for (int j = 0; j < i; ++j) {
      const Eigen::MatrixXd Jj = level_rows(a, s, h.level_tasks[j], Tinv);
      const Eigen::VectorXd acc = Jj * (Minv * x);
      const double scale = Jj.norm() * Minv.norm() * x.norm() + 1e-300;
      const double rel = acc.norm() / scale;
      worst = std::max(worst, rel);
      // The same wrench unprojected does accelerate the higher level: the check can fail.
      const double raw = (Jj * (Minv * w)).norm() / (Jj.norm() * Minv.norm() * w.norm() + 1e-300);
      CHECK(raw > 1e3 * rel);
      if (rel > 1e-10) std::printf("level %d -> level %d: |J_j M^-1 N_i J_i^T F| rel %.3e\n", i, j, rel);
      CHECK(rel <= 1e-10);
    }
  }
  return worst;
}

}  // namespace

// Created by a static initializer (before CppUTest's leak detector looks): the storage is large.
Assembly* const g_assembly = new Assembly;

TEST_GROUP(PassivityUnits){static Assembly & assembly(){return *g_assembly;
}
}
;

TEST(PassivityUnits, CoordinateChangeMatchesFiniteDifferencesAndGravityStructure) {
  Assembly& a = assembly();
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const HConfig q = random_config(rng, 0.4);
    const HTangent v = random_velocity(rng, 1.0);
    Setup s(4, HierarchyPreset::kIntOverCom, q, v);
    LONGS_EQUAL(static_cast<int>(PassivityStatus::kOk), static_cast<int>(a.assemble(s.in)));
    const double* nu = a.nu();
    // CoM velocity and CoM-frame angular velocity (world axes) by central differences.
    const double dt = 1e-6;
    mdl::Data<double, Humanoid> dp, dm;
    const HConfig qp = integrate(q, v, dt), qm = integrate(q, v, -dt);
    mdl::forward_kinematics(a.model(), dp, qp);
    mdl::forward_kinematics(a.model(), dm, qm);
    mdl::center_of_mass(a.model(), dp);
    mdl::center_of_mass(a.model(), dm);
    const Eigen::Vector3d cdot = (dp.com - dm.com) / (2 * dt);
    const Eigen::Matrix3d Rp = dp.nodes[0].oMi.R, Rm = dm.nodes[0].oMi.R;
    const Eigen::AngleAxisd aa(Eigen::Matrix3d(Rp * Rm.transpose()));
    const Eigen::Vector3d omega = aa.axis() * aa.angle() / (2 * dt);
    const Eigen::Map<const Eigen::Vector3d> nu_c(nu), nu_w(nu + 3);
    CHECK((nu_c - cdot).norm() <= 1e-6 * (1 + cdot.norm()));
    CHECK((nu_w - omega).norm() <= 1e-6 * (1 + omega.norm()));
    for (int j = 0; j < kHN; ++j) DOUBLES_EQUAL(v(6 + j), nu[6 + j], 0.0);
    // Gravity in CoM-base coordinates is (m g0; 0): T^{-T} g_v with g_v from core/model's RNEA.
    mdl::Data<double, Humanoid> dg;
    mdl::forward_kinematics(a.model(), dg, q);
    mdl::gravity(a.model(), dg);
    const HMat Tinv = dense_tinv(a.data());
    const HTangent g_nu = Tinv.transpose() * dg.g;
    HTangent expect = HTangent::Zero();
    for (int r = 0; r < 3; ++r) expect(r) = a.info().wrench_u[r];
    DOUBLES_EQUAL(Humanoid::kMass * 9.81, expect(2), 1e-9);
    CHECK((g_nu - expect).norm() <= 1e-10 * expect.norm());
    // M_nu against the dense formulation.
    const Eigen::Map<const HMat> Mnu(a.mass_matrix_nu());
    const HMat Mref = Tinv.transpose() * a.data().M * Tinv;
    CHECK((Mnu - Mref).norm() <= 1e-11 * Mref.norm());
    // Power: a frame's twist is the same in both coordinates (J_nu nu = J_v v).
    Eigen::Matrix<double, 6, kHNv> Jf;
    mdl::frame_jacobian(a.model(), a.data(), kLHand, mdl::Ref::kWorldAligned, Jf);
    Eigen::Matrix<double, 6, kHNv> Jn;
    for (int r = 0; r < 6; ++r) {
      HTangent row = Jf.row(r).transpose(), out;
      hqpctl::wbc::passivity::row_to_nu<double>(a.data().view(), kHNv, row.data(), out.data());
      Jn.row(r) = out.transpose();
    }
    const Eigen::Map<const HTangent> nuv(nu);
    CHECK((Jn * nuv - Jf * v).norm() <= 1e-11 * (1 + (Jf * v).norm()));
  }
}

TEST(PassivityUnits, NullSpacePropertyOnRandomConfigurationsForTableOneHierarchies) {
  Assembly& a = assembly();
  std::mt19937 rng(11);
  double worst = 0;
  for (HierarchyPreset h :
       {HierarchyPreset::kIntOverCom, HierarchyPreset::kComOverInt, HierarchyPreset::kConfinedSpaces}) {
    for (int trial = 0; trial < 15; ++trial) {
      const HConfig q = random_config(rng, 0.5);
      const HTangent v = random_velocity(rng, 0.5);
      const int nc = 2 + trial % 3;  // soles, + left knee, + both knees
      Setup s(nc, h, q, v);
      LONGS_EQUAL(static_cast<int>(PassivityStatus::kOk), static_cast<int>(a.assemble(s.in)));
      worst = std::max(worst, check_hierarchy(a, s, rng));
    }
  }
  std::printf("\nnull-space property, worst |J_j M^-1 N_i J_i^T F| / (|J_j||M^-1||N_i J_i^T F|): %.2e\n", worst);
}

TEST(PassivityUnits, RedundantContactsRankDeficientJbalAreHandled) {
  Assembly& a = assembly();
  std::mt19937 rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    const HConfig q = random_config(rng, 0.4);
    const HTangent v = random_velocity(rng, 0.5);
    // Soles and knee pads all 6-D plus a point on the left sole: 27 rows. A shank held in 6-D
    // leaves its foot only the 2 ankle joints, so each leg gives rank 6 + 2, the point none:
    // rank 16, 11 redundant rows (paper Sec. III-B.1, Fig. 2b).
    Setup s(5, HierarchyPreset::kConfinedSpaces, q, v);
    s.kinds[2] = 1;
    s.kinds[3] = 1;
    LONGS_EQUAL(static_cast<int>(PassivityStatus::kOk), static_cast<int>(a.assemble(s.in)));
    LONGS_EQUAL(27, a.info().level_rows[0]);
    const Eigen::MatrixXd Jbal = task_rows(a, s, TaskKind::kBalance, dense_tinv(a.data()));
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jbal);
    svd.setThreshold(1e-9);
    LONGS_EQUAL(16, static_cast<int>(svd.rank()));
    LONGS_EQUAL(16, a.info().rank[0]);
    LONGS_EQUAL(kHNv - 16, a.info().null_dim[1]);
    check_hierarchy(a, s, rng);
  }
}

TEST(PassivityUnits, BadInputIsAStatus) {
  Assembly& a = assembly();
  HConfig q = humanoid_stand();
  HTangent v = HTangent::Zero();
  Setup s(2, HierarchyPreset::kIntOverCom, q, v);
  q(9) = std::nan("");
  LONGS_EQUAL(static_cast<int>(PassivityStatus::kInvalidInput), static_cast<int>(a.assemble(s.in)));
  q(9) = 0;
  s.frames[0] = 999;
  LONGS_EQUAL(static_cast<int>(PassivityStatus::kInvalidInput), static_cast<int>(a.assemble(s.in)));
  s.frames[0] = kLSole;
  s.in.hierarchy.level_tasks[0] = task_bit(TaskKind::kCom);
  LONGS_EQUAL(static_cast<int>(PassivityStatus::kNotConfigured), static_cast<int>(a.assemble(s.in)));
}
