// core/model: bad input gives a clear status, never NaN outputs or a crash. No MuJoCo needed.
#include <cmath>
#include <limits>

#include "core/model/centroidal.h"
#include "core/model/dynamics.h"
#include "core/model/kinematics.h"
#include "core/model/robots/quadruped.h"

#include <CppUTest/TestHarness.h>  // last: its macros must not see std/Eigen headers

using namespace hqpctl::model;
using robots::Quadruped;

namespace {
using Q = Eigen::Matrix<double, Quadruped::kNq, 1>;
using V = Eigen::Matrix<double, Quadruped::kNv, 1>;

Q stand() {
  Q q;
  for (int i = 0; i < Quadruped::kNq; ++i) q[i] = Quadruped::kKey_stand[i];
  return q;
}
}  // namespace

TEST_GROUP(ModelErrors) {
  Model<double, Quadruped>* model = nullptr;
  Data<double, Quadruped>* data = nullptr;
  void setup() override {
    model = new Model<double, Quadruped>();
    data = new Data<double, Quadruped>();
  }
  void teardown() override {
    delete data;
    delete model;
  }
};

TEST(ModelErrors, NanInQGivesNonFiniteAndInvalidatesData) {
  CHECK(forward_kinematics(*model, *data, stand()) == Status::kOk);
  Q q = stand();
  q[8] = std::numeric_limits<double>::quiet_NaN();
  CHECK(forward_kinematics(*model, *data, q) == Status::kNonFinite);
  CHECK(crba(*model, *data) == Status::kNotComputed);
  CHECK(gravity(*model, *data) == Status::kNotComputed);
  CHECK(centroidal_map(*model, *data) == Status::kNotComputed);
  CHECK(data->M.allFinite());
}

TEST(ModelErrors, InfInVGivesNonFinite) {
  V v = V::Zero();
  v[3] = std::numeric_limits<double>::infinity();
  CHECK(forward_kinematics(*model, *data, stand(), v) == Status::kNonFinite);
  CHECK(nonlinear_effects(*model, *data) == Status::kNotComputed);
}

TEST(ModelErrors, ZeroQuaternionIsRejectedOthersNormalised) {
  Q q = stand();
  q[3] = q[4] = q[5] = q[6] = 0.0;
  CHECK(forward_kinematics(*model, *data, q) == Status::kBadQuaternion);
  // A non-unit quaternion is normalised: same placements as the unit one.
  Q q2 = stand();
  q2[3] = 2.0;
  CHECK(forward_kinematics(*model, *data, q2) == Status::kOk);
  Transform<double> X2;
  CHECK(frame_placement(*model, *data, 1, X2) == Status::kOk);
  CHECK(forward_kinematics(*model, *data, stand()) == Status::kOk);
  Transform<double> X1;
  CHECK(frame_placement(*model, *data, 1, X1) == Status::kOk);
  DOUBLES_EQUAL(0.0, (X1.p - X2.p).norm(), 1e-15);
}

TEST(ModelErrors, BadFrameIndexAndMissingVelocities) {
  CHECK(forward_kinematics(*model, *data, stand()) == Status::kOk);
  Eigen::Matrix<double, 6, Quadruped::kNv> J;
  CHECK(frame_jacobian(*model, *data, -1, Ref::kLocal, J) == Status::kBadIndex);
  CHECK(frame_jacobian(*model, *data, Quadruped::kNumFrames, Ref::kLocal, J) == Status::kBadIndex);
  Motion<double> a;
  CHECK(frame_bias_acceleration(*model, *data, 0, Ref::kLocal, a) == Status::kNotComputed);
  CHECK(aba(*model, *data, V::Zero()) == Status::kNotComputed);
}

TEST(ModelErrors, AbaRejectsNonFiniteTau) {
  CHECK(forward_kinematics(*model, *data, stand(), V::Zero()) == Status::kOk);
  V tau = V::Zero();
  tau[7] = std::numeric_limits<double>::quiet_NaN();
  CHECK(aba(*model, *data, tau) == Status::kNonFinite);
  CHECK(data->qdd.allFinite());
}

TEST(ModelErrors, NamedFramesAndStandingGravity) {
  constexpr int fl = find_frame<Quadruped>("FL_foot");
  static_assert(fl >= 0, "FL_foot frame exists");
  static_assert(find_frame<Quadruped>("nope") == -1, "unknown name gives -1");
  static_assert(find_joint<Quadruped>("RR_knee") >= 0, "RR_knee joint exists");
  // Independent physics check: the base's generalized gravity force in z is m g.
  CHECK(forward_kinematics(*model, *data, stand()) == Status::kOk);
  CHECK(gravity(*model, *data) == Status::kOk);
  DOUBLES_EQUAL(Quadruped::kMass * 9.81, data->g[2], 1e-9);
  // The stand keyframe was designed with the foot centres at z = r = 0.02 m under the hips.
  Transform<double> X;
  CHECK(frame_placement(*model, *data, fl, X) == Status::kOk);
  DOUBLES_EQUAL(0.02, X.p.z(), 1e-6);
  DOUBLES_EQUAL(0.22, X.p.x(), 1e-6);
  DOUBLES_EQUAL(0.16, X.p.y(), 1e-6);
}
