#pragma once
// A configuration of the passivity controller for core/model's humanoid (host_sim/models/
// humanoid.xml): six balancing contacts configured as in the paper's experiments I-III (soles
// 6-D kSurface, knee pads and hands kNormal, Table II parameters adapted to this robot's soles),
// the hands as interaction end effectors, the "Int. over CoM" hierarchy, gains for standing.
// Used by the tests and by host_sim/bench/wbc_bench; a starting point for other setups.
#include "core/model/kinematics.h"
#include "core/model/robots/humanoid.h"
#include "core/model/centroidal.h"
#include "core/wbc/passivity/passivity_controller.h"

namespace hqpctl::wbc::passivity {

enum class HumanoidContact : int { kLSole = 0, kRSole = 1, kLKnee = 2, kRKnee = 3, kLHand = 4, kRHand = 5 };

template <class T>
using HumanoidPassivity = PassivityController<T, model::robots::Humanoid, 6, 2>;

/// Table II row for a sole (surface) / knee pad or hand (normal force only).
template <class T>
ContactSpec<T> humanoid_contact_spec(HumanoidContact c) {
  using model::find_frame;
  using R = model::robots::Humanoid;
  ContactSpec<T> s;
  const int frames[6] = {find_frame<R>("l_sole"),     find_frame<R>("r_sole"), find_frame<R>("l_knee_pad"),
                         find_frame<R>("r_knee_pad"), find_frame<R>("l_hand"), find_frame<R>("r_hand")};
  s.frame = frames[static_cast<int>(c)];
  if (c == HumanoidContact::kLSole || c == HumanoidContact::kRSole) {
    // Sole 0.22 x 0.11 m centred on the site; the CoP box keeps 2 cm (x) and 1 cm (y) margin.
    s.kind = ContactKind::kSurface;
    s.fz_min = T(20);
    s.fz_max = T(900);
    s.mu = T(0.4);
    s.px_min = T(-0.09);
    s.px_max = T(0.09);
    s.py_min = T(-0.045);
    s.py_max = T(0.045);
    const T w[6] = {T(1e-3), T(1e-3), T(1e-3), T(1), T(1), T(1)};  // paper: forces rather than torques
    for (int i = 0; i < 6; ++i) s.weight[i] = w[i];
  } else if (c == HumanoidContact::kLKnee || c == HumanoidContact::kRKnee) {
    s.kind = ContactKind::kNormal;
    s.fz_min = T(50);
    s.fz_max = T(900);
    s.weight[0] = T(1e-3);
  } else {
    s.kind = ContactKind::kNormal;
    s.fz_min = T(20);
    s.fz_max = T(100);
    s.weight[0] = T(1);  // hands are costly (paper, Experiment III)
  }
  s.transition_time = T(0.5);
  return s;
}

/// Configures contacts (soles active, the others released), hands as interaction end effectors,
/// gains and the hierarchy. Returns the first non-Ok status.
template <class T>
PassivityStatus configure_humanoid(HumanoidPassivity<T>& c, HierarchyPreset h = HierarchyPreset::kIntOverCom) {
  ContactSpec<T> specs[6];
  for (int k = 0; k < 6; ++k) specs[k] = humanoid_contact_spec<T>(static_cast<HumanoidContact>(k));
  PassivityStatus s = c.set_contacts(specs, 6);
  if (s != PassivityStatus::kOk) return s;
  c.set_activation(static_cast<int>(HumanoidContact::kLSole), T(1));
  c.set_activation(static_cast<int>(HumanoidContact::kRSole), T(1));
  InteractionSpec<T> hands[2];
  for (int k = 0; k < 2; ++k) {
    hands[k].frame = specs[4 + k].frame;
    hands[k].gains.k_lin.setConstant(T(200));
    hands[k].gains.d_lin.setConstant(T(20));
    hands[k].gains.k_ang.setConstant(T(10));
    hands[k].gains.d_ang.setConstant(T(1));
  }
  s = c.set_interactions(hands, 2);
  if (s != PassivityStatus::kOk) return s;
  PassivityOptions<T>& o = c.options();
  o.com_gains.k_lin << T(1500), T(1500), T(2000);
  o.com_gains.d_lin << T(500), T(500), T(600);
  o.com_gains.k_ang.setConstant(T(600));
  o.com_gains.d_ang.setConstant(T(80));
  o.posture_k = T(30);
  o.posture_d = T(3);
  c.set_hierarchy(Hierarchy::preset(h));
  return PassivityStatus::kOk;
}

/// References = the given configuration at rest: CoM, base orientation, hand poses, posture.
template <class T>
PassivityStatus hold_configuration(HumanoidPassivity<T>& c, const typename HumanoidPassivity<T>::ConfigVector& q) {
  auto& a = c.assembly();
  if (model::forward_kinematics(a.model(), a.data(), q) != model::Status::kOk ||
      model::center_of_mass(a.model(), a.data()) != model::Status::kOk)
    return PassivityStatus::kInvalidInput;
  CartesianReference<T>& com = c.com_reference();
  com = CartesianReference<T>{};
  com.position = a.data().com;
  com.orientation = Eigen::Quaternion<T>(q(3), q(4), q(5), q(6)).normalized();
  for (int k = 0; k < 2; ++k) {
    model::Transform<T> X;
    const int f = humanoid_contact_spec<T>(static_cast<HumanoidContact>(4 + k)).frame;
    model::frame_placement(a.model(), a.data(), f, X);
    CartesianReference<T>& r = c.interaction_reference(k);
    r = CartesianReference<T>{};
    r.position = X.p;
    r.orientation = Eigen::Quaternion<T>(X.R);
  }
  c.posture_reference() = q.template tail<HumanoidPassivity<T>::kN>();
  return PassivityStatus::kOk;
}

}  // namespace hqpctl::wbc::passivity
