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
  c.px_min = -0.07;
  c.px_max = 0.13;
  c.py_min = -0.045;
  c.py_max = 0.045;
  const double w[6] = {1e-3, 1e-3, 1e-3, 1, 1, 1};
  std::copy(w, w + 6, c.weight);
  return c;
}
ContactSpec<double> knee_surface(int frame) {
  ContactSpec<double> c = foot_surface(frame);
  c.px_min = -0.15;
  c.px_max = 0.03;
  c.py_min = -0.015;
  c.py_max = 0.015;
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
    if (s.kind == ContactKind::kNormal)
      fl.z() = 1;
    else if (i < 3)
      fl(i) = 1;
    else
      ml(i - 3) = 1;
    const Eigen::Vector3d f = pl.R * fl;
    G.col(i) << f, (pl.p - c).cross(f) + pl.R * ml;
  }
  return G;
}

/// The world wrench [force; moment about c] of F_bal.
Eigen::Matrix<double, 6, 1> total_wrench(const std::vector<ContactSpec<double>>& cs, const std::vector<Placement>& pls,
                                         const Eigen::Vector3d& c, const Vec& F) {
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
  Mat joint_map(const std::vector<ContactSpec<double>>& cs, const std::vector<Placement>& pls, Mat* base_part) {
    int m = 0;
    for (const auto& c : cs) m += balance_ref::dim(c.kind);
    Mat out(R::kNv, m);
    int o = 0;
    for (size_t k = 0; k < cs.size(); ++k) {
      Eigen::Matrix<double, 6, R::kNv> J;
      CHECK(model::frame_jacobian(model, data, cs[k].frame, model::Ref::kWorldAligned, J) == model::Status::kOk);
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

/// One static case as the distribution's input: Xi's top rows are the grasp map about the CoM
/// (from the contact placements); with torque rows, the bottom rows are J^T (joint part, from
/// core/model's frame Jacobians) and xi_rest's tail is -g(q), so Xi_l F + xi_rest = J^T F - g
/// = -tau, the static joint torque, limited by the robot's torque limits.
struct StaticProblem {
  std::vector<ContactSpec<double>> contacts;
  std::vector<Placement> pls;
  Eigen::Vector3d com;
  Mat Xi, base, jt;
  Vec rest, wu, tau_max, g;
  double mg = 0;
  int n = 0, m = 0;
  DistributionInput<double> input() const {
    DistributionInput<double> in;
    in.contacts = contacts.data();
    in.num_contacts = static_cast<int>(contacts.size());
    in.xi_bal = Xi.data();
    in.xi_rest = rest.data();
    in.wrench_u = wu.data();
    in.tau_max = tau_max.data();
    in.n = n;
    return in;
  }
};

template <class R>
StaticProblem make_static(Robot<R>& robot, const StaticCase& sc, bool torque_rows) {
  StaticProblem sp;
  sp.contacts = sc.contacts;
  sp.com = robot.com;
  for (size_t k = 0; k < sc.contacts.size(); ++k) sp.pls.push_back(robot.place(sc.contacts[k].frame, sc.axes[k]));
  Mat top(6, 0);
  for (size_t k = 0; k < sc.contacts.size(); ++k) {
    const Mat G = grasp_columns(sc.contacts[k], sp.pls[k], robot.com);
    top.conservativeResize(6, top.cols() + G.cols());
    top.rightCols(G.cols()) = G;
  }
  sp.m = static_cast<int>(top.cols());
  sp.jt = robot.joint_map(sc.contacts, sp.pls, &sp.base);
  sp.g = robot.data.g;
  sp.n = torque_rows ? R::kNumJoints : 0;
  sp.Xi.resize(6 + sp.n, sp.m);
  sp.Xi.topRows(6) = top;
  sp.rest = Vec::Zero(6 + sp.n);
  sp.tau_max.resize(sp.n);
  if (torque_rows) {
    sp.Xi.bottomRows(sp.n) = sp.jt;
    sp.rest.tail(sp.n) = -sp.g.tail(sp.n);
    for (int i = 0; i < sp.n; ++i) sp.tau_max(i) = R::kJoints[i].torque_limit;
  }
  sp.mg = robot.model.mass() * 9.81;
  sp.wu = Vec::Zero(6);
  sp.wu(2) = sp.mg;  // sum of contact forces = -m g0 = (0, 0, m |g|); moments about the CoM = 0
  return sp;
}

/// Newton-Euler about the CoM (from the placements, not from Xi), the base rows of the static
/// equation g(q) = J^T F (core/model's gravity), torque limits and the contact inequalities, all
/// to the relative tolerance tol.
void check_static(const StaticProblem& sp, const Vec& F, double tol, const std::vector<double>* act = nullptr) {
  const Eigen::Matrix<double, 6, 1> w = total_wrench(sp.contacts, sp.pls, sp.com, F);
  CHECK(std::fabs(w(2) - sp.mg) <= tol * sp.mg);
  CHECK(w.head(2).norm() <= tol * sp.mg);
  CHECK(w.tail(3).norm() <= tol * sp.mg * 1.0);  // N m: lever arms are ~1 m
  const Vec base_res = sp.g.head(6) - sp.base * F;
  CHECK(base_res.norm() <= tol * sp.mg);
  if (sp.n > 0) {
    const Vec tau = sp.g.tail(sp.n) - sp.jt * F;
    for (int i = 0; i < sp.n; ++i) CHECK(std::fabs(tau(i)) <= sp.tau_max(i) * (1 + tol));
  }
  int o = 0;
  for (size_t k = 0; k < sp.contacts.size(); ++k) {
    check_contact(sp.contacts[k], act != nullptr ? (*act)[k] : 1.0, F.data() + o, tol);
    o += balance_ref::dim(sp.contacts[k].kind);
  }
}

template <class R>
void run_static(Robot<R>& robot, const StaticCase& sc, bool torque_rows, Dist& dist) {
  const StaticProblem sp = make_static(robot, sc, torque_rows);
  Vec F(sp.m);
  const DistributionStatus st = dist.solve(sp.input(), F.data());
  if (st != DistributionStatus::kOk)
    std::printf("%s: %s (qp %s)\n", sc.name, to_string(st), qp::to_string(dist.qp_status()));
  CHECK(st == DistributionStatus::kOk);
  check_static(sp, F, 1e-8);
}

}  // namespace

TEST_GROUP(ContactSpecs){};

TEST(ContactSpecs, ValidateNamesEachFault) {
  ContactSpec<double> c = foot_surface(1);
  CHECK(validate(c) == ContactSpecStatus::kOk);
  ContactSpec<double> b = c;
  b.kind = static_cast<ContactKind>(9);
  CHECK(validate(b) == ContactSpecStatus::kUnknownKind);
  b = c;
  b.mu = std::nan("");
  CHECK(validate(b) == ContactSpecStatus::kNonFinite);
  b = c;
  b.weight[5] = kInf;
  CHECK(validate(b) == ContactSpecStatus::kNonFinite);
  b = c;
  b.frame = -1;
  CHECK(validate(b) == ContactSpecStatus::kBadFrame);
  b = c;
  b.fz_min = 1000;
  CHECK(validate(b) == ContactSpecStatus::kBadForceBounds);
  b = c;
  b.fz_min = -1;
  CHECK(validate(b) == ContactSpecStatus::kBadForceBounds);
  b = c;
  b.mu = -0.1;
  CHECK(validate(b) == ContactSpecStatus::kBadFriction);
  b = c;
  b.px_min = 0.2;
  CHECK(validate(b) == ContactSpecStatus::kBadCopArea);
  b = c;
  b.weight[3] = 0;
  CHECK(validate(b) == ContactSpecStatus::kBadWeight);
  b = c;
  b.transition_time = -1;
  CHECK(validate(b) == ContactSpecStatus::kBadTransitionTime);
  // Fields a kind does not use are not judged: kNormal ignores mu, the CoP box and weight[1..5].
  b = knee_normal(1);
  b.mu = -1;
  b.px_min = 1;
  b.weight[4] = 0;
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
  h->q[3] = std::cos(0.03);
  h->q[5] = std::sin(0.03);
  h->update();
  const std::vector<StaticCase> stand = {
      {"soles kSurface", {foot_surface(ls), foot_surface(rs)}, {Axes::kFloor, Axes::kFloor}},
      {"soles + knees kNormal",
       {foot_surface(ls), foot_surface(rs), knee_normal(lk), knee_normal(rk)},
       {Axes::kFloor, Axes::kFloor, Axes::kFlipped, Axes::kFlipped}},
      {"soles + hands kNormal",
       {foot_surface(ls), foot_surface(rs), hand_normal(lh), hand_normal(rh)},
       {Axes::kFloor, Axes::kFloor, Axes::kFlipped, Axes::kFlipped}},
  };
  for (const StaticCase& sc : stand) {
    run_static(*h, sc, false, *dist);
    run_static(*h, sc, true, *dist);
  }
  // Kneeling (Experiment IV): thighs vertical, shanks horizontal (knee pi/2), pads facing down
  // onto the floor; contact z (flipped site z) points up into the robot.
  h->pose(Humanoid::kKey_stand);
  h->q[9] = 0;
  h->q[10] = M_PI / 2;
  h->q[15] = 0;
  h->q[16] = M_PI / 2;
  h->update();
  const StaticCase knees = {
      "knees-only kSurface", {knee_surface(lk), knee_surface(rk)}, {Axes::kFlipped, Axes::kFlipped}};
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
  const StaticCase four = {"4 feet",
                           {foot_point(fl), foot_point(fr), foot_point(rl), foot_point(rr)},
                           {Axes::kFloor, Axes::kFloor, Axes::kFloor, Axes::kFloor}};
  run_static(*r, four, false, *dist);
  run_static(*r, four, true, *dist);
  // Three feet: the CoM must be inside the triangle FL-FR-RR; the RR-FL diagonal passes near the
  // centre at the stand pose, so the test shifts the CoM towards the front by pitching the legs.
  const StaticCase three = {
      "3 feet", {foot_point(fl), foot_point(fr), foot_point(rr)}, {Axes::kFloor, Axes::kFloor, Axes::kFloor}};
  r->q[8] += 0.25;
  r->q[11] += 0.25;
  r->q[14] += 0.25;
  r->q[17] += 0.25;  // hip flex: feet back
  r->update();
  run_static(*r, three, false, *dist);
  run_static(*r, three, true, *dist);
}

namespace {

/// A random contact set, feasible by construction (F0 satisfies every row) unless built
/// infeasible on purpose (then the test's own bound proves it, see make_infeasible).
struct RandomSet {
  std::vector<ContactSpec<double>> cs;
  std::vector<double> act;
  Mat Xi;
  Vec rest, wu, tau_max;
  bool infeasible = false;
  bool duplicated = false;
  bool rank_deficient = false;
  DistributionInput<double> input() const {
    DistributionInput<double> in;
    in.contacts = cs.data();
    in.num_contacts = static_cast<int>(cs.size());
    in.activation = act.data();
    in.xi_bal = Xi.data();
    in.xi_rest = rest.size() ? rest.data() : nullptr;
    in.wrench_u = wu.data();
    in.tau_max = tau_max.data();
    in.n = static_cast<int>(Xi.rows()) - 6;
    return in;
  }
};

struct Rng {
  std::mt19937 gen;
  explicit Rng(unsigned seed) : gen(seed) {}
  double u(double a, double b) { return std::uniform_real_distribution<double>(a, b)(gen); }
  int i(int a, int b) { return std::uniform_int_distribution<int>(a, b)(gen); }
  double logu(double a, double b) { return std::exp(u(std::log(a), std::log(b))); }
  Eigen::Matrix3d rotation() {
    Eigen::Quaterniond q(u(-1, 1), u(-1, 1), u(-1, 1), u(-1, 1));
    q.normalize();
    return q.toRotationMatrix();
  }
  Mat dense(int r, int c) {
    Mat M(r, c);
    for (int a = 0; a < r; ++a)
      for (int b = 0; b < c; ++b) M(a, b) = u(-1, 1);
    return M;
  }
};

ContactSpec<double> random_spec(Rng& r) {
  const int kk = r.i(0, 2);
  ContactSpec<double> c;
  c.kind = kk == 0 ? ContactKind::kPoint : kk == 1 ? ContactKind::kSurface : ContactKind::kNormal;
  c.frame = r.i(0, 15);
  c.fz_min = r.i(0, 3) == 0 ? 0 : r.u(0, 60);
  c.fz_max = c.fz_min + r.u(20, 900);
  c.mu = r.u(0.1, 1.0);
  c.px_min = -r.u(0.01, 0.15);
  c.px_max = r.u(0.01, 0.15);
  c.py_min = -r.u(0.01, 0.06);
  c.py_max = r.u(0.01, 0.06);
  if (r.i(0, 9) == 0) {
    c.px_min = 0.02;
    c.px_max = 0.08;
  }  // area not containing the origin
  if (r.i(0, 4) == 0) c.mu_torsion = r.u(0, 0.05);
  const bool force_cheap = r.i(0, 1) == 0;  // Table II style: forces 1e-3, moments 1
  for (int i = 0; i < 6; ++i) {
    c.weight[i] = force_cheap ? (i < 3 ? 1e-3 : 1.0) : r.logu(1e-3, 1.0);
    if (c.kind == ContactKind::kNormal && i == 0 && force_cheap) c.weight[0] = 1e-3;
    c.f_def[i] = r.i(0, 1) == 0 ? 0 : (i < 3 ? r.u(-50, 200) : r.u(-5, 5));
  }
  c.transition_time = 0.5;
  return c;
}

/// A wrench inside the contact model scaled by a.
void feasible_wrench(Rng& r, const ContactSpec<double>& c, double a, double* f) {
  const double fz = a * (c.fz_min + r.u(0, 1) * (c.fz_max - c.fz_min));
  if (c.kind == ContactKind::kNormal) {
    f[0] = fz;
    return;
  }
  f[0] = c.mu * fz * r.u(-1, 1);
  f[1] = c.mu * fz * r.u(-1, 1);
  f[2] = fz;
  if (c.kind != ContactKind::kSurface) return;
  f[3] = fz * r.u(c.py_min, c.py_max);
  f[4] = -fz * r.u(c.px_min, c.px_max);
  f[5] = balance_ref::torsion(c) * fz * r.u(-1, 1);
}

RandomSet make_random(Rng& r, bool infeasible) {
  RandomSet s;
  const int nc = r.i(2, 6);
  std::vector<Placement> pls;
  for (int k = 0; k < nc; ++k) {
    s.cs.push_back(random_spec(r));
    const double roll = r.u(0, 1);
    s.act.push_back(infeasible || roll < 0.6 ? 1.0 : roll < 0.8 ? r.u(0, 1) : 0.0);
    Placement p{r.rotation(), Eigen::Vector3d(r.u(-0.6, 0.6), r.u(-0.6, 0.6), r.u(-1.0, 0.2))};
    if (k > 0 && r.i(0, 3) == 0) {  // redundant: a second contact on the same frame
      p = pls[static_cast<size_t>(r.i(0, k - 1))];
      s.duplicated = true;
    }
    pls.push_back(p);
  }
  int m = 0;
  for (const auto& c : s.cs) m += balance_ref::dim(c.kind);
  const int n = r.i(0, 3) == 0 ? 0 : r.i(1, 12);
  s.Xi.resize(6 + n, m);
  const bool geometric = infeasible || r.i(0, 1) == 0;
  if (geometric) {
    int o = 0;
    for (int k = 0; k < nc; ++k) {
      const Mat G = grasp_columns(s.cs[k], pls[k], Eigen::Vector3d::Zero());
      s.Xi.block(0, o, 6, G.cols()) = G;
      o += static_cast<int>(G.cols());
    }
  } else {  // dense, rank-deficient top rows: rank <= 5
    const int rank = r.i(1, std::min(5, m));
    s.Xi.topRows(6) = r.dense(6, rank) * r.dense(rank, m);
    s.rank_deficient = true;
  }
  if (n > 0) {
    const int rb = r.i(1, std::min(n, m));
    s.Xi.bottomRows(n) = 3.0 * r.dense(n, rb) * r.dense(rb, m);
  }
  if (r.i(0, 1) == 0) {
    s.rest.resize(6 + n);
    for (int i = 0; i < 6 + n; ++i) s.rest(i) = r.u(-20, 20);
  }
  Vec rest = Vec::Zero(6 + n);
  if (s.rest.size()) rest = s.rest;
  Vec F0(m);
  int o = 0;
  for (int k = 0; k < nc; ++k) {
    feasible_wrench(r, s.cs[k], s.act[k], F0.data() + o);
    o += balance_ref::dim(s.cs[k].kind);
  }
  s.wu = s.Xi.topRows(6) * F0 + rest.head(6);
  s.tau_max.resize(n);
  const Vec t0 = (s.Xi.bottomRows(n) * F0 + rest.tail(n)).cwiseAbs();
  for (int i = 0; i < n; ++i) {
    const int mode = r.i(0, 9);
    s.tau_max(i) = mode == 0 ? kInf : mode < 4 ? t0(i) : mode < 7 ? t0(i) * (1 + 0.2 * r.u(0, 1)) : 3 * t0(i) + 10;
  }
  if (infeasible) {
    // World z force of a contact <= fz_max (|n_z| + mu (|t1_z| + |t2_z|)) (pyramid, f_z <= a fz_max):
    // demand 20 % more than the sum of these bounds.
    double zmax = 0;
    for (int k = 0; k < nc; ++k) {
      const Eigen::Matrix3d& R = pls[k].R;
      const ContactSpec<double>& c = s.cs[k];
      zmax += c.fz_max * (std::fabs(R(2, 2)) +
                          (c.kind == ContactKind::kNormal ? 0 : c.mu * (std::fabs(R(2, 0)) + std::fabs(R(2, 1)))));
    }
    s.wu(2) = rest(2) + 1.2 * zmax + 1;
    s.infeasible = true;
  }
  return s;
}

struct Worst {
  double primal = 0, stat = 0, gap = 0, objdiff = 0;
  int torque_active = 0;  ///< solutions with a torque row (7) at its limit
};

/// The test's KKT certificate of one solution, core/qp's objective against the test's, and the
/// contact inequalities evaluated from the wrench.
void check_random_solution(const RandomSet& s, const Vec& F, const Dist& dist, int t, Worst* w) {
  const balance_ref::Problem p = balance_ref::build(s.cs, s.act, s.Xi, s.rest, s.wu, s.tau_max);
  const balance_ref::Certificate c = balance_ref::certify(p, F);
  w->primal = std::max(w->primal, c.primal_rel);
  w->stat = std::max(w->stat, c.stationarity_rel);
  w->gap = std::max(w->gap, c.gap_rel);
  // core/qp's objective 1/2 F'QF - F_def'QF = the reference's minus 1/2 F_def'Q F_def.
  const double shift = 0.5 * p.fd.cwiseProduct(p.w).dot(p.fd);
  const bool qp_ran = dist.qp_status() != qp::Status::kNotSolved;  // not: every contact released
  const double objdiff =
      !qp_ran ? 0
              : std::fabs(dist.qp_objective() + shift - c.objective) / std::max({std::fabs(c.objective), shift, 1e-9});
  w->objdiff = std::max(w->objdiff, objdiff);
  if (c.primal_rel > 1e-8 || c.stationarity_rel > 1e-6 || c.gap_rel > 1e-6 || objdiff > 1e-6)
    std::printf("set %d: primal %.2e stat %.2e gap %.2e objective %.2e (active %d)\n", t, c.primal_rel,
                c.stationarity_rel, c.gap_rel, objdiff, c.active);
  CHECK(c.primal_rel <= 1e-8);
  CHECK(c.stationarity_rel <= 1e-6);
  CHECK(c.gap_rel <= 1e-6);
  CHECK(objdiff <= 1e-6);
  const int n = static_cast<int>(s.Xi.rows()) - 6;
  Vec rest = Vec::Zero(6 + n);
  if (s.rest.size()) rest = s.rest;
  const Vec tau = s.Xi.bottomRows(n) * F + rest.tail(n);
  bool hit = false;
  for (int i = 0; i < n; ++i) hit |= std::isfinite(s.tau_max(i)) && std::fabs(tau(i)) >= s.tau_max(i) * (1 - 1e-9);
  w->torque_active += hit;
  int o = 0;
  for (size_t k = 0; k < s.cs.size(); ++k) {
    check_contact(s.cs[k], s.act[k], F.data() + o, 1e-8);
    o += balance_ref::dim(s.cs[k].kind);
  }
}

double median(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

}  // namespace

TEST_GROUP(WrenchDistributionRandom){};

// 500 random sets (25 infeasible by construction) against the test's KKT certificate.
TEST(WrenchDistributionRandom, KktCertificateOnRandomContactSets) {
  std::unique_ptr<Dist> dist(new Dist());
  Rng r(20261217);
  const int kSets = 500;
  std::vector<int> iters;
  int infeasible_built = 0, infeasible_reported = 0, dup = 0, rankdef = 0;
  Worst worst;
  std::int64_t heap = 0;
  for (int t = 0; t < kSets; ++t) {
    const bool infeasible = t % 20 == 7;
    const RandomSet s = make_random(r, infeasible);
    const int m = static_cast<int>(s.Xi.cols());
    Vec F = Vec::Constant(m, std::nan(""));
    const DistributionInput<double> in = s.input();
    test::AllocationCounter counter;
    const DistributionStatus st = dist->solve(in, F.data());
    heap += counter.allocations();
    for (int i = 0; i < m; ++i) CHECK(std::isfinite(F(i)));
    if (infeasible) {
      ++infeasible_built;
      if (st == DistributionStatus::kInfeasible) ++infeasible_reported;
      continue;
    }
    if (st != DistributionStatus::kOk)
      std::printf("set %d: %s (qp %s), m %d n %d\n", t, to_string(st), qp::to_string(dist->qp_status()), m,
                  static_cast<int>(s.Xi.rows()) - 6);
    CHECK(st == DistributionStatus::kOk);
    if (st != DistributionStatus::kOk) continue;
    iters.push_back(dist->iterations());
    dup += s.duplicated;
    rankdef += s.rank_deficient;
    check_random_solution(s, F, *dist, t, &worst);
  }
  std::printf(
      "\nrandom sets: %d feasible solved (%d with duplicated frames, %d dense rank-deficient, "
      "%d with a torque row at its limit), %d/%d infeasible-by-construction reported infeasible\n"
      "iterations median %.0f max %d; worst primal %.1e stationarity %.1e gap %.1e objective %.1e\n",
      static_cast<int>(iters.size()), dup, rankdef, worst.torque_active, infeasible_reported, infeasible_built,
      median(iters), iters.empty() ? 0 : *std::max_element(iters.begin(), iters.end()), worst.primal, worst.stat,
      worst.gap, worst.objdiff);
  CHECK(test::heap_counting_active());
  LONGS_EQUAL(0, heap);
  LONGS_EQUAL(kSets - infeasible_built, static_cast<int>(iters.size()));
  LONGS_EQUAL(infeasible_built, infeasible_reported);
  CHECK(worst.torque_active >= 50);
  CHECK(dup >= 50);
}

namespace {

/// The humanoid leaning forward (as in the static test) with soles kSurface and knees kNormal
/// (Table II), torque rows J^T with xi_rest = -g(q).
StaticProblem humanoid_soles_knees(Robot<Humanoid>& h, bool torque_rows) {
  using model::find_frame;
  constexpr int ls = find_frame<Humanoid>("l_sole"), rs = find_frame<Humanoid>("r_sole");
  constexpr int lk = find_frame<Humanoid>("l_knee_pad"), rk = find_frame<Humanoid>("r_knee_pad");
  h.pose(Humanoid::kKey_stand);
  h.q[3] = std::cos(0.03);
  h.q[5] = std::sin(0.03);
  h.update();
  const StaticCase sc = {"soles + knees",
                         {foot_surface(ls), foot_surface(rs), knee_normal(lk), knee_normal(rk)},
                         {Axes::kFloor, Axes::kFloor, Axes::kFlipped, Axes::kFlipped}};
  return make_static(h, sc, torque_rows);
}

}  // namespace

TEST_GROUP(WrenchDistributionRamp){};

// The knees are activated at t = 0.1 s and released at t = 0.9 s with transition_time 0.5 s;
// the distribution runs at 1 kHz on a fixed configuration.
//
// Bound. a(t) is C1 with |a'| <= 1.5 / T_r, so |a(t + dt) - a(t)| <= 1.5 dt / T_r. The QP's
// solution depends on a only through the knees' bounds a fz_min <= f_z <= a fz_max. While a
// knee's f_z is strictly inside them, a small change of a leaves the solution unchanged; while
// it sits on one, f_z = a b (b <= fz_max) and the soles s take up the difference through (5):
// with no sole or torque row active, s = argmin over G_s s = w - G_k k, so
// ds/da = -W_s^-1 G_s' (G_s W_s^-1 G_s')^-1 G_k b. Hence per step
//   |delta f_z, knee| <= 1.5 dt / T_r * fz_max,   |delta s_i| <= 1.5 dt / T_r * sum_k |S_ik| fz_max_k
// with S = W_s^-1 G_s' (G_s W_s^-1 G_s')^-1 G_k (computed here from the grasp map), and the torque
// tau = g - J^T F changes by at most |J^T| times those. The test checks that no sole or torque
// row is active during the run (the premise of S), so the bound is the derived one, and that
// switching the knees on in one step would break it by more than 10x.
TEST(WrenchDistributionRamp, PerMillisecondChangeBelowDerivedBound) {
  std::unique_ptr<Robot<Humanoid>> h(new Robot<Humanoid>());
  const StaticProblem sp = humanoid_soles_knees(*h, true);
  const double Tr = sp.contacts[2].transition_time, dt = 1e-3;
  // S: soles = columns 0..11 of the grasp map, knees = 12, 13.
  const Mat Gs = sp.Xi.topLeftCorner(6, 12), Gk = sp.Xi.block(0, 12, 6, 2);
  Vec ws(12);
  for (int i = 0; i < 12; ++i) ws(i) = sp.contacts[i / 6].weight[i % 6];
  const Mat Wi = ws.cwiseInverse().asDiagonal();
  const Mat S = Wi * Gs.transpose() * (Gs * Wi * Gs.transpose()).inverse() * Gk;
  const double da = 1.5 * dt / Tr;
  Vec bound(14);
  for (int i = 0; i < 12; ++i) bound(i) = da * (S.row(i).cwiseAbs().sum() * 900);
  bound(12) = bound(13) = da * 900;
  const Vec tau_bound = sp.jt.cwiseAbs() * bound;

  std::unique_ptr<Dist> dist(new Dist());
  ContactActivation<double> knee(Tr);
  std::vector<double> act(4, 1.0);
  DistributionInput<double> in = sp.input();
  in.activation = act.data();
  Vec F(14), prev(14);
  Vec max_change = Vec::Zero(14), max_tau_change = Vec::Zero(sp.n);
  std::int64_t heap = 0;
  bool premise = true;
  double plateau = 0;
  const std::vector<double> all_on(4, 1.0);
  const balance_ref::Problem p = balance_ref::build(sp.contacts, all_on, sp.Xi, sp.rest, sp.wu, sp.tau_max);
  for (int step = 0; step <= 1600; ++step) {
    const double t = step * dt;
    if (step == 100) knee.activate(t);
    if (step == 900) knee.release(t);
    act[2] = act[3] = knee.value(t);
    test::AllocationCounter counter;
    const DistributionStatus st = dist->solve(in, F.data());
    heap += counter.allocations();
    CHECK(st == DistributionStatus::kOk);
    if (t < 0.1 || t >= 0.9 + Tr) {  // released: exactly zero
      CHECK(F(12) == 0.0 && F(13) == 0.0);
    }
    if (step > 0) {
      max_change = max_change.cwiseMax((F - prev).cwiseAbs());
      max_tau_change = max_tau_change.cwiseMax((sp.jt * (F - prev)).cwiseAbs());
    }
    prev = F;
    if (step == 700) plateau = F(12);
    // Premise of S: no sole row and no torque row active (those rows do not depend on a).
    const Vec slack = p.h - p.G * F;
    for (int i = 0; i < 2 * 11; ++i) premise &= slack(i) > 1e-6 * 900;  // the soles' 22 rows come first
    for (int i = p.G.rows() - 2 * sp.n; i < p.G.rows(); ++i) premise &= slack(i) > 1e-6;
    if (step % 10 == 0) check_static(sp, F, 1e-8, &act);  // every 10th: Debug/ASan run time
    for (int k = 2; k < 4; ++k) {
      CHECK(F(10 + k) >= act[k] * 50 * (1 - 1e-9) - 1e-9);
      CHECK(F(10 + k) <= act[k] * 900 * (1 + 1e-9) + 1e-9);
    }
  }
  CHECK(test::heap_counting_active());
  LONGS_EQUAL(0, heap);
  CHECK(premise);
  double worst = 0;
  for (int i = 0; i < 14; ++i) {
    CHECK(max_change(i) <= bound(i) * (1 + 1e-6) + 1e-9);
    if (bound(i) > 1e-6) worst = std::max(worst, max_change(i) / bound(i));
  }
  for (int i = 0; i < sp.n; ++i) CHECK(max_tau_change(i) <= tau_bound(i) * (1 + 1e-6) + 1e-9);
  // Without the ramp: the a = 0 -> 1 step.
  act[2] = act[3] = 0;
  Vec F0(14), F1(14);
  CHECK(dist->solve(in, F0.data()) == DistributionStatus::kOk);
  act[2] = act[3] = 1;
  CHECK(dist->solve(in, F1.data()) == DistributionStatus::kOk);
  const double step_ratio = ((F1 - F0).cwiseAbs().cwiseQuotient(bound)).maxCoeff();
  std::printf(
      "\nramp: knee f_z %.1f N when active, max change %.3f N/ms (bound %.3f); worst component "
      "change / bound %.3f (components with bound > 1e-6); largest torque change %.3f N m/ms; "
      "a one-step switch would be %.0fx the bound\n",
      plateau, std::max(max_change(12), max_change(13)), bound(12), worst, max_tau_change.maxCoeff(), step_ratio);
  CHECK(step_ratio > 10);
}

TEST_GROUP(WrenchDistributionApi){};

// kUnchanged only when P and A are bit-identical: a change of activation a (bounds only) keeps
// the matrices, a change of Xi, a weight or the set of released contacts does not.
TEST(WrenchDistributionApi, MatricesUnchangedOnlyWhenBitIdentical) {
  std::unique_ptr<Robot<Humanoid>> h(new Robot<Humanoid>());
  StaticProblem sp = humanoid_soles_knees(*h, false);
  constexpr int kV = 36, kR = 6 + kMaxContactRows * 6;
  std::vector<double> P(kV * kV), q(kV), A(kR * kV), l(kR), u(kR);
  std::vector<int> map(kV);
  DistributionStorage<double> st;
  st.max_contacts = 6;
  st.max_joints = 0;
  st.max_vars = kV;
  st.max_rows = kR;
  st.P = P.data();
  st.q = q.data();
  st.A = A.data();
  st.l = l.data();
  st.u = u.data();
  st.var_map = map.data();
  WrenchDistributionCore<double> core(st);
  std::vector<double> act = {1, 1, 0.3, 0.3};
  DistributionInput<double> in = sp.input();
  in.activation = act.data();
  qp::ProblemView<double> v;
  qp::Matrices mat = qp::Matrices::kUnchanged;
  CHECK(core.build(in, &v, &mat) == DistributionStatus::kOk);
  CHECK(mat == qp::Matrices::kChanged);  // first build
  LONGS_EQUAL(14, v.n);
  LONGS_EQUAL(6 + 2 * 11 + 2, v.m);
  CHECK(core.build(in, &v, &mat) == DistributionStatus::kOk);
  CHECK(mat == qp::Matrices::kUnchanged);
  act[2] = 0.7;
  CHECK(core.build(in, &v, &mat) == DistributionStatus::kOk);
  CHECK(mat == qp::Matrices::kUnchanged);
  sp.Xi(3, 4) += 1e-15;
  CHECK(core.build(in, &v, &mat) == DistributionStatus::kOk);
  CHECK(mat == qp::Matrices::kChanged);
  sp.contacts[0].weight[1] *= 2;
  CHECK(core.build(in, &v, &mat) == DistributionStatus::kOk);
  CHECK(mat == qp::Matrices::kChanged);
  act[2] = 0;  // left knee released: one variable fewer
  CHECK(core.build(in, &v, &mat) == DistributionStatus::kOk);
  CHECK(mat == qp::Matrices::kChanged);
  LONGS_EQUAL(13, v.n);
}

TEST(WrenchDistributionApi, BadInputGivesStatusesAndNoNaN) {
  std::unique_ptr<Robot<Humanoid>> h(new Robot<Humanoid>());
  const StaticProblem base = humanoid_soles_knees(*h, true);
  std::unique_ptr<Dist> dist(new Dist());
  auto run = [&](StaticProblem sp, const std::vector<double>* act, int num_contacts, int n) {
    int written = 0;  // m_bal of the contacts passed (unknown kind: 0)
    const int nc = num_contacts >= 0 ? num_contacts : static_cast<int>(sp.contacts.size());
    for (int k = 0; k < nc; ++k) written += contact_dim(sp.contacts[static_cast<size_t>(k)].kind);
    DistributionInput<double> in = sp.input();
    if (act != nullptr) in.activation = act->data();
    if (num_contacts >= 0) in.num_contacts = num_contacts;
    if (n >= 0) in.n = n;
    std::vector<double> F(64, std::nan(""));
    const DistributionStatus st = dist->solve(in, F.data());
    for (int i = 0; i < written; ++i) CHECK(F[static_cast<size_t>(i)] == 0.0);  // zeros, not NaN
    CHECK(dist->qp_status() == qp::Status::kNotSolved);
    return st;
  };
  StaticProblem sp = base;
  sp.Xi(2, 3) = std::nan("");
  CHECK(run(sp, nullptr, -1, -1) == DistributionStatus::kInvalidInput);
  sp = base;
  sp.wu(1) = kInf;
  CHECK(run(sp, nullptr, -1, -1) == DistributionStatus::kInvalidInput);
  sp = base;
  sp.rest(8) = std::nan("");
  CHECK(run(sp, nullptr, -1, -1) == DistributionStatus::kInvalidInput);
  sp = base;
  sp.tau_max(3) = -1;
  CHECK(run(sp, nullptr, -1, -1) == DistributionStatus::kInvalidInput);
  sp = base;
  sp.tau_max(3) = std::nan("");
  CHECK(run(sp, nullptr, -1, -1) == DistributionStatus::kInvalidInput);
  sp = base;
  sp.contacts[1].fz_min = 1000;  // inverted bounds
  CHECK(run(sp, nullptr, -1, -1) == DistributionStatus::kInvalidInput);
  sp = base;
  sp.contacts[0].px_max = -0.1;  // inverted CoP box
  CHECK(run(sp, nullptr, -1, -1) == DistributionStatus::kInvalidInput);
  sp = base;
  sp.contacts[2].kind = static_cast<ContactKind>(5);
  CHECK(run(sp, nullptr, -1, -1) == DistributionStatus::kInvalidInput);
  const std::vector<double> bad_act = {1, 1, 1.5, 1};
  CHECK(run(base, &bad_act, -1, -1) == DistributionStatus::kInvalidInput);
  const std::vector<double> nan_act = {1, std::nan(""), 1, 1};
  CHECK(run(base, &nan_act, -1, -1) == DistributionStatus::kInvalidInput);
  CHECK(run(base, nullptr, 0, -1) == DistributionStatus::kInvalidInput);
  CHECK(run(base, nullptr, -1, kMaxJ + 1) == DistributionStatus::kCapacityExceeded);
  // Too many contacts: 7 > MaxContacts (the storage behind the pointer has 7 entries).
  sp = base;
  std::vector<ContactSpec<double>> seven(7, base.contacts[0]);
  sp.contacts = seven;
  CHECK(run(sp, nullptr, 7, -1) == DistributionStatus::kCapacityExceeded);
  // Null output.
  DistributionInput<double> in = base.input();
  CHECK(dist->solve(in, nullptr) == DistributionStatus::kInvalidInput);
  // A valid input afterwards solves (the instance recovers).
  Vec F(base.m);
  CHECK(dist->solve(base.input(), F.data()) == DistributionStatus::kOk);
  check_static(base, F, 1e-8);
}

// Released contacts only: F = 0 is the answer when (5) holds at 0, kInfeasible otherwise.
TEST(WrenchDistributionApi, AllReleased) {
  std::unique_ptr<Robot<Humanoid>> h(new Robot<Humanoid>());
  StaticProblem sp = humanoid_soles_knees(*h, false);
  std::unique_ptr<Dist> dist(new Dist());
  std::vector<double> act(4, 0.0);
  DistributionInput<double> in = sp.input();
  in.activation = act.data();
  Vec F = Vec::Constant(sp.m, 1.0);
  CHECK(dist->solve(in, F.data()) == DistributionStatus::kInfeasible);  // the weight is unsupported
  CHECK(F.cwiseAbs().maxCoeff() == 0.0);
  sp.wu.setZero();
  in = sp.input();
  in.activation = act.data();
  F.setConstant(1.0);
  CHECK(dist->solve(in, F.data()) == DistributionStatus::kOk);
  CHECK(F.cwiseAbs().maxCoeff() == 0.0);
}

TEST_GROUP(WrenchDistributionFloat){};

// The float instantiation on the static cases: same checks, float-appropriate tolerance.
TEST(WrenchDistributionFloat, StaticCasesToFloatTolerance) {
  std::unique_ptr<Robot<Humanoid>> h(new Robot<Humanoid>());
  std::unique_ptr<Robot<Quadruped>> r(new Robot<Quadruped>());
  using model::find_frame;
  constexpr int fl = find_frame<Quadruped>("FL_foot"), fr = find_frame<Quadruped>("FR_foot");
  constexpr int rl = find_frame<Quadruped>("RL_foot"), rr = find_frame<Quadruped>("RR_foot");
  r->pose(Quadruped::kKey_stand);
  r->update();
  const StaticCase four = {"4 feet",
                           {foot_point(fl), foot_point(fr), foot_point(rl), foot_point(rr)},
                           {Axes::kFloor, Axes::kFloor, Axes::kFloor, Axes::kFloor}};
  const std::vector<StaticProblem> cases = {humanoid_soles_knees(*h, false), humanoid_soles_knees(*h, true),
                                            make_static(*r, four, true)};
  std::unique_ptr<DistF> dist(new DistF());
  double worst = 0;
  for (const StaticProblem& sp : cases) {
    std::vector<ContactSpec<float>> cf;
    for (const auto& c : sp.contacts) {
      ContactSpec<float> f;
      f.kind = c.kind;
      f.frame = c.frame;
      f.fz_min = static_cast<float>(c.fz_min);
      f.fz_max = static_cast<float>(c.fz_max);
      f.mu = static_cast<float>(c.mu);
      f.px_min = static_cast<float>(c.px_min);
      f.px_max = static_cast<float>(c.px_max);
      f.py_min = static_cast<float>(c.py_min);
      f.py_max = static_cast<float>(c.py_max);
      for (int i = 0; i < 6; ++i) {
        f.weight[i] = static_cast<float>(c.weight[i]);
        f.f_def[i] = static_cast<float>(c.f_def[i]);
      }
      f.transition_time = static_cast<float>(c.transition_time);
      f.mu_torsion = static_cast<float>(c.mu_torsion);
      cf.push_back(f);
    }
    const Eigen::MatrixXf Xi = sp.Xi.cast<float>();
    const Eigen::VectorXf rest = sp.rest.cast<float>(), wu = sp.wu.cast<float>(), tm = sp.tau_max.cast<float>();
    DistributionInput<float> in;
    in.contacts = cf.data();
    in.num_contacts = static_cast<int>(cf.size());
    in.xi_bal = Xi.data();
    in.xi_rest = rest.data();
    in.wrench_u = wu.data();
    in.tau_max = tm.data();
    in.n = sp.n;
    Eigen::VectorXf F(sp.m);
    test::AllocationCounter counter;
    const DistributionStatus st = dist->solve(in, F.data());
    LONGS_EQUAL(0, counter.allocations());
    CHECK(st == DistributionStatus::kOk);
    const Vec Fd = F.cast<double>();
    check_static(sp, Fd, 1e-5);
    const Eigen::Matrix<double, 6, 1> w = total_wrench(sp.contacts, sp.pls, sp.com, Fd);
    worst = std::max(worst, (w - sp.wu).cwiseAbs().maxCoeff() / sp.mg);
  }
  std::printf("\nfloat static cases: worst Newton-Euler residual / (m g) %.1e\n", worst);
}
