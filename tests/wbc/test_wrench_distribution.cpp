// Tests of core/wbc/balance: the contact model (6), the activation ramp and the balancing-wrench
// distribution QP (5)-(7). References: Newton-Euler about the CoM computed here from core/model's
// kinematics and CoM (and core/model's gravity torques for the base rows), the contact
// inequalities evaluated here from the spec (CoP from the wrench, |f_t| <= mu f_z), and on random
// sets a KKT certificate computed here (balance_reference.h: NNLS multipliers, Lagrange dual
// bound), never core/qp's own multipliers or residuals.
//
// Humanoid contact frames: the MJCF's l/r_knee_pad and l/r_hand sites have z pointing OUT of
// the pad / hand (host_sim/models/humanoid.xml); contact.h wants z pointing into the robot, so
// the tests use those sites rotated by pi about their x axis (R_site * diag(1, -1, -1)). Soles
// and quadruped feet touch flat ground: their contact frames are the floor's (world axes, z up)
// at the frame's origin (the quadruped's foot sites turn with the shank, so their own axes are
// not the ground normal).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "balance_reference.h"
#include "core/model/centroidal.h"
#include "core/model/dynamics.h"
#include "core/model/kinematics.h"
#include "core/model/robots/humanoid.h"
#include "core/model/robots/quadruped.h"
#include "core/wbc/balance/wrench_distribution.h"
#include "tests/support/alloc_counter.h"

// CppUTest last: its leak detector redefines new for the code that follows.
#include <CppUTest/TestHarness.h>

using namespace hqpctl;
using namespace hqpctl::wbc;
using balance_ref::Mat;
using balance_ref::Vec;
using model::robots::Humanoid;
using model::robots::Quadruped;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxC = 6;
constexpr int kMaxJ = 25;
using Dist = WrenchDistribution<double, kMaxC, kMaxJ>;
using DistF = WrenchDistribution<float, kMaxC, kMaxJ>;

/// Axes of a contact frame: the site's, the site's turned by pi about x, or the floor's.
enum class Axes : std::uint8_t { kSite = 0, kFlipped = 1, kFloor = 2 };

struct Placement {
  Eigen::Matrix3d R;  ///< contact axes in world
  Eigen::Vector3d p;  ///< contact origin in world
};

ContactSpec<double> spec(ContactKind kind, int frame, double fz_min, double fz_max, double mu) {
  ContactSpec<double> c;
  c.kind = kind;
  c.frame = frame;
  c.fz_min = fz_min;
  c.fz_max = fz_max;
  c.mu = mu;
  c.transition_time = 0.5;
  return c;
}

// Table II rows (weights: forces 1e-3, moments 1; hands 1/40).
ContactSpec<double> foot_surface(int frame) {
  ContactSpec<double> c = spec(ContactKind::kSurface, frame, 50, 900, 0.4);
  c.px_min = -0.07; c.px_max = 0.13; c.py_min = -0.045; c.py_max = 0.045;
  const double w[6] = {1e-3, 1e-3, 1e-3, 1, 1, 1};
  std::copy(w, w + 6, c.weight);
  return c;
}
ContactSpec<double> knee_surface(int frame) {
  ContactSpec<double> c = foot_surface(frame);
  c.px_min = -0.15; c.px_max = 0.03; c.py_min = -0.015; c.py_max = 0.015;
  return c;
}
ContactSpec<double> knee_normal(int frame) {
  ContactSpec<double> c = spec(ContactKind::kNormal, frame, 50, 900, 0.4);
  c.weight[0] = 1e-3;
  return c;
}
ContactSpec<double> hand_normal(int frame) {
  ContactSpec<double> c = spec(ContactKind::kNormal, frame, 20, 100, 0.4);
  c.weight[0] = 1.0 / 40.0;
  return c;
}
ContactSpec<double> foot_point(int frame) {
  ContactSpec<double> c = spec(ContactKind::kPoint, frame, 0, 150, 0.6);
  c.weight[0] = c.weight[1] = c.weight[2] = 1e-2;
  return c;
}

/// World wrench [force; moment about c] of each unit component of a contact: 6 x dim.
Mat grasp_columns(const ContactSpec<double>& s, const Placement& pl, const Eigen::Vector3d& c) {
  const int d = balance_ref::dim(s.kind);
  Mat G(6, d);
  for (int i = 0; i < d; ++i) {
    Eigen::Vector3d fl = Eigen::Vector3d::Zero(), ml = Eigen::Vector3d::Zero();
    if (s.kind == ContactKind::kNormal) fl.z() = 1;
    else if (i < 3) fl(i) = 1;
    else ml(i - 3) = 1;
    const Eigen::Vector3d f = pl.R * fl;
    G.col(i) << f, (pl.p - c).cross(f) + pl.R * ml;
  }
  return G;
}

/// The world wrench [force; moment about c] of F_bal.
Eigen::Matrix<double, 6, 1> total_wrench(const std::vector<ContactSpec<double>>& cs,
                                         const std::vector<Placement>& pls, const Eigen::Vector3d& c,
                                         const Vec& F) {
  Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
  int o = 0;
  for (size_t k = 0; k < cs.size(); ++k) {
    const int d = balance_ref::dim(cs[k].kind);
    w += grasp_columns(cs[k], pls[k], c) * F.segment(o, d);
    o += d;
  }
  return w;
}

/// Contact inequalities of one contact checked directly (CoP from the wrench, pyramid): the
/// largest violation in N (forces) or m (CoP), relative tolerance tol.
void check_contact(const ContactSpec<double>& c, double a, const double* f, double tol) {
  const double fz = f[balance_ref::fz_index(c.kind)];
  const double ftol = tol * c.fz_max + 1e-12;
  CHECK(fz >= a * c.fz_min - ftol);
  CHECK(fz <= a * c.fz_max + ftol);
  if (c.kind == ContactKind::kNormal) return;
  CHECK(std::fabs(f[0]) <= c.mu * fz + ftol);
  CHECK(std::fabs(f[1]) <= c.mu * fz + ftol);
  if (c.kind != ContactKind::kSurface) return;
  if (fz > 1e-9) {
    const double px = -f[4] / fz, py = f[3] / fz;  // CoP of a wrench at the origin, z normal
    CHECK(px >= c.px_min - tol && px <= c.px_max + tol);
    CHECK(py >= c.py_min - tol && py <= c.py_max + tol);
    CHECK(std::fabs(f[5]) <= balance_ref::torsion(c) * fz + ftol);
  } else {
    CHECK(std::fabs(f[3]) + std::fabs(f[4]) + std::fabs(f[5]) <= ftol);
  }
}

template <class R>
struct Robot {
  model::Model<double, R> model;
  model::Data<double, R> data;
  typename model::Model<double, R>::ConfigVector q;
  Eigen::Vector3d com;
  void pose(const double* key) {
    for (int i = 0; i < R::kNq; ++i) q[i] = key[i];
  }
  void update() {
    CHECK(model::forward_kinematics(model, data, q) == model::Status::kOk);
    CHECK(model::center_of_mass(model, data) == model::Status::kOk);
    CHECK(model::gravity(model, data) == model::Status::kOk);
    com = data.com;
  }
  Placement place(int frame, Axes axes) {
    model::Transform<double> X;
    CHECK(model::frame_placement(model, data, frame, X) == model::Status::kOk);
    Placement p{X.R, X.p};
    if (axes == Axes::kFlipped) p.R = p.R * Eigen::Vector3d(1, -1, -1).asDiagonal();
    if (axes == Axes::kFloor) p.R.setIdentity();
    return p;
  }
  /// Columns of J^T (joint part) mapping each contact component to joint torques: n x m.
  Mat joint_map(const std::vector<ContactSpec<double>>& cs, const std::vector<Placement>& pls,
                Mat* base_part) {
    int m = 0;
    for (const auto& c : cs) m += balance_ref::dim(c.kind);
    Mat out(R::kNv, m);
    int o = 0;
    for (size_t k = 0; k < cs.size(); ++k) {
      Eigen::Matrix<double, 6, R::kNv> J;
      CHECK(model::frame_jacobian(model, data, cs[k].frame, model::Ref::kWorldAligned, J) ==
            model::Status::kOk);
      const Mat G = grasp_columns(cs[k], pls[k], pls[k].p);  // wrench about the frame origin
      out.middleCols(o, G.cols()) = J.transpose() * G;
      o += static_cast<int>(G.cols());
    }
    *base_part = out.topRows(6);
    return out.bottomRows(R::kNv - 6);
  }
};

struct StaticCase {
  const char* name;
  std::vector<ContactSpec<double>> contacts;
  std::vector<Axes> axes;
};

/// Solves one static case (optionally with torque rows J^T and the joint gravity torques as
/// xi_rest) and checks Newton-Euler about the CoM, the base rows of g(q) - J^T F, and the
/// contact inequalities.
template <class R>
void run_static(Robot<R>& robot, const StaticCase& sc, bool torque_rows, Dist& dist) {
  std::vector<Placement> pls;
  for (size_t k = 0; k < sc.contacts.size(); ++k) pls.push_back(robot.place(sc.contacts[k].frame, sc.axes[k]));
  Mat top(6, 0);
  for (size_t k = 0; k < sc.contacts.size(); ++k) {
    const Mat G = grasp_columns(sc.contacts[k], pls[k], robot.com);
    top.conservativeResize(6, top.cols() + G.cols());
    top.rightCols(G.cols()) = G;
  }
  const int m = static_cast<int>(top.cols());
  Mat base;
  const Mat jt = robot.joint_map(sc.contacts, pls, &base);
  const int n = torque_rows ? R::kNumJoints : 0;
  Mat Xi(6 + n, m);
  Xi.topRows(6) = top;
  Vec rest = Vec::Zero(6 + n), tau_max(n);
  if (torque_rows) {
    Xi.bottomRows(n) = jt;  // -tau = J^T F - g(q) (static torques), so xi_rest = -g
    rest.tail(n) = -robot.data.g.tail(n);
    for (int i = 0; i < n; ++i) tau_max(i) = R::kJoints[i].torque_limit;
  }
  const double mg = robot.model.mass() * 9.81;
  Vec wu = Vec::Zero(6);
  wu(2) = mg;  // sum of contact forces = -m g0 = (0, 0, m |g|); moments about the CoM = 0
  DistributionInput<double> in;
  in.contacts = sc.contacts.data();
  in.num_contacts = static_cast<int>(sc.contacts.size());
  in.xi_bal = Xi.data();
  in.xi_rest = rest.data();
  in.wrench_u = wu.data();
  in.tau_max = tau_max.data();
  in.n = n;
  Vec F(m);
  const DistributionStatus st = dist.solve(in, F.data());
  if (st != DistributionStatus::kOk) std::printf("%s: %s (qp %s)\n", sc.name, to_string(st), qp::to_string(dist.qp_status()));
  CHECK(st == DistributionStatus::kOk);
  // Newton-Euler about the CoM, computed from the contact placements (not from Xi).
  const Eigen::Matrix<double, 6, 1> w = total_wrench(sc.contacts, pls, robot.com, F);
  CHECK(std::fabs(w(2) - mg) <= 1e-8 * mg);
  CHECK(w.head(2).norm() <= 1e-8 * mg);
  CHECK(w.tail(3).norm() <= 1e-8 * mg * 1.0);  // moments in N m; lever arms ~1 m
  // Base rows of the static equation g(q) = J^T F (core/model's gravity, base coordinates).
  const Vec base_res = robot.data.g.head(6) - base * F;
  CHECK(base_res.norm() <= 1e-8 * mg);
  if (torque_rows) {
    const Vec tau = robot.data.g.tail(n) - jt * F;
    for (int i = 0; i < n; ++i) CHECK(std::fabs(tau(i)) <= tau_max(i) * (1 + 1e-9));
  }
  int o = 0;
  for (const auto& c : sc.contacts) {
    check_contact(c, 1.0, F.data() + o, 1e-9);
    o += balance_ref::dim(c.kind);
  }
}

}  // namespace

TEST_GROUP(ContactSpecs){};

TEST(ContactSpecs, ValidateNamesEachFault) {
  ContactSpec<double> c = foot_surface(1);
  CHECK(validate(c) == ContactSpecStatus::kOk);
  ContactSpec<double> b = c; b.kind = static_cast<ContactKind>(9);
  CHECK(validate(b) == ContactSpecStatus::kUnknownKind);
  b = c; b.mu = std::nan("");
  CHECK(validate(b) == ContactSpecStatus::kNonFinite);
  b = c; b.weight[5] = kInf;
  CHECK(validate(b) == ContactSpecStatus::kNonFinite);
  b = c; b.frame = -1;
  CHECK(validate(b) == ContactSpecStatus::kBadFrame);
  b = c; b.fz_min = 1000;
  CHECK(validate(b) == ContactSpecStatus::kBadForceBounds);
  b = c; b.fz_min = -1;
  CHECK(validate(b) == ContactSpecStatus::kBadForceBounds);
  b = c; b.mu = -0.1;
  CHECK(validate(b) == ContactSpecStatus::kBadFriction);
  b = c; b.px_min = 0.2;
  CHECK(validate(b) == ContactSpecStatus::kBadCopArea);
  b = c; b.weight[3] = 0;
  CHECK(validate(b) == ContactSpecStatus::kBadWeight);
  b = c; b.transition_time = -1;
  CHECK(validate(b) == ContactSpecStatus::kBadTransitionTime);
  // Fields a kind does not use are not judged: kNormal ignores mu, the CoP box and weight[1..5].
  b = knee_normal(1); b.mu = -1; b.px_min = 1; b.weight[4] = 0;
  CHECK(validate(b) == ContactSpecStatus::kOk);
  // The derived torsion coefficient: mu * (max |px| + max |py|).
  DOUBLES_EQUAL(0.4 * (0.13 + 0.045), torsion_coefficient(c), 1e-15);
  c.mu_torsion = 0.01;
  DOUBLES_EQUAL(0.01, torsion_coefficient(c), 0);
}

TEST(ContactSpecs, ActivationRampIsSmoothAndBounded) {
  ContactActivation<double> a(0.4);
  DOUBLES_EQUAL(0, a.value(0), 0);
  a.activate(1.0);
  DOUBLES_EQUAL(0, a.value(0.999), 0);
  DOUBLES_EQUAL(0, a.value(1.0), 0);
  DOUBLES_EQUAL(0.5, a.value(1.2), 1e-15);
  DOUBLES_EQUAL(1, a.value(1.4), 0);
  DOUBLES_EQUAL(1, a.value(9), 0);
  double max_rate = 0, prev = a.value(1.0);
  for (int i = 1; i <= 400000; ++i) {
    const double t = 1.0 + i * 1e-6, v = a.value(t);
    max_rate = std::max(max_rate, std::fabs(v - prev) / 1e-6);
    prev = v;
  }
  CHECK(max_rate <= 1.5 / 0.4 * (1 + 1e-6));
  CHECK(max_rate >= 1.5 / 0.4 * (1 - 1e-3));
  // Release half-way through: continues from the current value, no step.
  ContactActivation<double> b(0.4);
  b.activate(0);
  const double mid = b.value(0.1);
  b.release(0.1);
  DOUBLES_EQUAL(mid, b.value(0.1), 0);
  DOUBLES_EQUAL(mid, b.value(0.1 + 1e-9), 1e-8);
  DOUBLES_EQUAL(0, b.value(0.5), 0);
  ContactActivation<double> step(0.0, true);
  DOUBLES_EQUAL(1, step.value(-5), 0);
  step.release(2);
  DOUBLES_EQUAL(0, step.value(2.0 + 1e-12), 0);
}

TEST_GROUP(WrenchDistributionStatic) {
  std::unique_ptr<Dist> dist;
  void setup() override { dist.reset(new Dist()); }
  void teardown() override { dist.reset(); }
};

TEST(WrenchDistributionStatic, HumanoidNewtonEulerAndContactModel) {
  std::unique_ptr<Robot<Humanoid>> h(new Robot<Humanoid>());
  using model::find_frame;
  constexpr int ls = find_frame<Humanoid>("l_sole"), rs = find_frame<Humanoid>("r_sole");
  constexpr int lk = find_frame<Humanoid>("l_knee_pad"), rk = find_frame<Humanoid>("r_knee_pad");
  constexpr int lh = find_frame<Humanoid>("l_hand"), rh = find_frame<Humanoid>("r_hand");
  // Standing, leaning forward by 0.06 rad about the base (CoM ~6 cm ahead): the knee pads then
  // press against something in front as in Experiment I, whose normal forces (>= 50 N each) push
  // the robot back; upright, their moment would need the soles' CoP at or behind the heel edge.
  h->pose(Humanoid::kKey_stand);
  h->q[3] = std::cos(0.03); h->q[5] = std::sin(0.03);
  h->update();
  const std::vector<StaticCase> stand = {
      {"soles kSurface", {foot_surface(ls), foot_surface(rs)}, {Axes::kFloor, Axes::kFloor}},
      {"soles + knees kNormal", {foot_surface(ls), foot_surface(rs), knee_normal(lk), knee_normal(rk)},
       {Axes::kFloor, Axes::kFloor, Axes::kFlipped, Axes::kFlipped}},
      {"soles + hands kNormal", {foot_surface(ls), foot_surface(rs), hand_normal(lh), hand_normal(rh)},
       {Axes::kFloor, Axes::kFloor, Axes::kFlipped, Axes::kFlipped}},
  };
  for (const StaticCase& sc : stand) {
    run_static(*h, sc, false, *dist);
    run_static(*h, sc, true, *dist);
  }
  // Kneeling (Experiment IV): thighs vertical, shanks horizontal (knee pi/2), pads facing down
  // onto the floor; contact z (flipped site z) points up into the robot.
  h->pose(Humanoid::kKey_stand);
  h->q[9] = 0; h->q[10] = M_PI / 2; h->q[15] = 0; h->q[16] = M_PI / 2;
  h->update();
  const StaticCase knees = {"knees-only kSurface", {knee_surface(lk), knee_surface(rk)}, {Axes::kFlipped, Axes::kFlipped}};
  const Placement pk = h->place(lk, Axes::kFlipped);
  CHECK(pk.R.col(2).z() > 0.999);  // the pose is what the comment says
  run_static(*h, knees, false, *dist);
  run_static(*h, knees, true, *dist);
}

TEST(WrenchDistributionStatic, QuadrupedFourAndThreeFeet) {
  std::unique_ptr<Robot<Quadruped>> r(new Robot<Quadruped>());
  using model::find_frame;
  constexpr int fl = find_frame<Quadruped>("FL_foot"), fr = find_frame<Quadruped>("FR_foot");
  constexpr int rl = find_frame<Quadruped>("RL_foot"), rr = find_frame<Quadruped>("RR_foot");
  r->pose(Quadruped::kKey_stand);
  r->update();
  const StaticCase four = {"4 feet", {foot_point(fl), foot_point(fr), foot_point(rl), foot_point(rr)},
                           {Axes::kFloor, Axes::kFloor, Axes::kFloor, Axes::kFloor}};
  run_static(*r, four, false, *dist);
  run_static(*r, four, true, *dist);
  // Three feet: the CoM must be inside the triangle FL-FR-RR; the RR-FL diagonal passes near the
  // centre at the stand pose, so the test shifts the CoM towards the front by pitching the legs.
  const StaticCase three = {"3 feet", {foot_point(fl), foot_point(fr), foot_point(rr)}, {Axes::kFloor, Axes::kFloor, Axes::kFloor}};
  r->q[8] += 0.25; r->q[11] += 0.25; r->q[14] += 0.25; r->q[17] += 0.25;  // hip flex: feet back
  r->update();
  run_static(*r, three, false, *dist);
  run_static(*r, three, true, *dist);
}
