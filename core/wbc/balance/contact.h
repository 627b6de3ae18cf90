#pragma once
// Contacts of the multi-contact balancing controller (Henze et al., Sec. III-A, eq. (6), Table II)
// as values: kind, frame, the parameters of one Table II row, and the activation ramp.
//
// Components are in the CONTACT FRAME (a named robot frame; its z axis is the surface normal
// pointing into the robot); the wrench acts at the frame origin. Component order per kind:
//   kPoint   : [f_x, f_y, f_z]
//   kSurface : [f_x, f_y, f_z, tau_x, tau_y, tau_z]
//   kNormal  : [f_z]
// The linear inequalities of one contact (eq. (6) plus the torsion rows, README.md "Rows (6) of
// one contact") are written by wrench_distribution.cpp.
#include <cstdint>

namespace hqpctl::wbc {

enum class ContactKind : std::uint8_t {
  kPoint = 0,    ///< 3-D force at the frame origin
  kSurface = 1,  ///< 6-D wrench, rectangular centre-of-pressure area in the frame's x-y plane
  kNormal = 2,   ///< normal force f_z only (the paper's knees and hands, Experiments I-III)
};

/// Number of wrench components of a contact of this kind (0 for an unknown kind).
constexpr int contact_dim(ContactKind kind) {
  return kind == ContactKind::kPoint ? 3 : kind == ContactKind::kSurface ? 6 : kind == ContactKind::kNormal ? 1 : 0;
}

/// Index of f_z among the kind's components (-1 for an unknown kind).
constexpr int contact_fz_index(ContactKind kind) {
  return kind == ContactKind::kPoint ? 2 : kind == ContactKind::kSurface ? 2 : kind == ContactKind::kNormal ? 0 : -1;
}

/// Largest number of inequality rows one contact adds to the distribution QP (kSurface: f_z
/// bounds 1, friction pyramid 4, CoP 4, torsion 2; README.md "Rows (6) of one contact").
inline constexpr int kMaxContactRows = 11;

/// Number of inequality rows (6) of a contact of this kind (0 for an unknown kind).
constexpr int contact_num_rows(ContactKind kind) {
  return kind == ContactKind::kPoint ? 5 : kind == ContactKind::kSurface ? 11 : kind == ContactKind::kNormal ? 1 : 0;
}

/// One row of the paper's Table II. Every field is used by validate(); the distribution QP
/// reads the ones of the contact's kind (mu: kPoint, kSurface; CoP box and mu_torsion: kSurface).
template <class T>
struct ContactSpec {
  ContactKind kind = ContactKind::kPoint;
  int frame = 0;                   ///< frame index in the robot description (core/model)
  T fz_min = T(0);                 ///< N, >= 0: unilaterality with a minimum normal force
  T fz_max = T(0);                 ///< N, >= fz_min
  T mu = T(0);                     ///< friction pyramid |f_x|, |f_y| <= mu f_z (paper's mu tilde)
  T px_min = T(0), px_max = T(0);  ///< CoP area in the contact frame, m (kSurface only):
  T py_min = T(0), py_max = T(0);  ///< px_min f_z <= -tau_y <= px_max f_z, py_min f_z <= tau_x <= py_max f_z
  T weight[6] = {T(1), T(1), T(1), T(1), T(1), T(1)};  ///< diagonal of Q (> 0), kind's order
  T f_def[6] = {T(0), T(0), T(0), T(0), T(0), T(0)};   ///< default wrench F_def, kind's order
  T transition_time = T(0);                            ///< s, >= 0: activation/release ramp duration (0 = step)
  /// kSurface only: torsion row |tau_z| <= mu_torsion f_z (m). Negative (the default): derived
  /// from the pyramid and the CoP box, mu * (max(|px_min|, |px_max|) + max(|py_min|, |py_max|)),
  /// the largest torsion point forces inside the box obeying the pyramid can produce. The paper's
  /// (6) has no tau_z row; this one makes a released contact's tau_z exactly 0 and ramp with f_z.
  T mu_torsion = T(-1);
};

enum class ContactSpecStatus : std::uint8_t {
  kOk = 0,
  kUnknownKind = 1,
  kNonFinite = 2,          ///< a parameter is NaN or infinite
  kBadFrame = 3,           ///< frame < 0
  kBadForceBounds = 4,     ///< fz_min < 0 or fz_min > fz_max
  kBadFriction = 5,        ///< mu < 0 (kPoint, kSurface)
  kBadCopArea = 6,         ///< px_min > px_max or py_min > py_max (kSurface)
  kBadWeight = 7,          ///< a weight of the kind's components <= 0
  kBadTransitionTime = 8,  ///< transition_time < 0
};

/// One inequality row of the contact model (6): lo <= c1 F[j1] + c2 F[j2] <= hi, with j1, j2
/// indices among the contact's own components (j2 = -1: one entry). A one-sided row has the
/// other bound at -/+ 1e20 (core/qp's and core/hqp's "no bound").
template <class T>
struct ContactRow {
  int j1 = 0;
  T c1 = T(0);
  int j2 = -1;
  T c2 = T(0);
  T lo = T(0);
  T hi = T(0);
};

/// The rows (6) of one contact at activation a (README.md "Rows (6) of one contact", in that
/// order) into rows[0 .. contact_num_rows(kind)); returns their number (0 for an unknown kind).
/// The distribution QP and the inverse-dynamics HQP (id_hqp/) both write these.
template <class T>
int contact_model_rows(const ContactSpec<T>& spec, T a, ContactRow<T>* rows);

/// Checks one spec (only the fields its kind uses, plus kind, frame, fz bounds and
/// transition_time). The CoP box need not contain the frame origin: an offset area is a valid
/// model (then f_z > 0 needs tau != 0). mu = 0 is valid (frictionless: f_x = f_y = 0).
template <class T>
ContactSpecStatus validate(const ContactSpec<T>& spec);

/// The torsion coefficient the tau_z rows use (see ContactSpec::mu_torsion).
template <class T>
T torsion_coefficient(const ContactSpec<T>& spec);

/// Activation ramp a(t) in [0, 1] of one contact: 0 = released (the contact's wrench is forced to
/// exactly 0), 1 = fully active. activate(t0) / release(t0) start a C1 smoothstep
/// s(x) = 3x^2 - 2x^3 from the current value to 1 / 0 over transition_time, so the bounds a*fz_min,
/// a*fz_max have no step and no rate step; |da/dt| <= 1.5 / transition_time. A ramp started
/// mid-way (release during activation) continues from the current value (no step).
template <class T>
class ContactActivation {
 public:
  ContactActivation() = default;
  explicit ContactActivation(T transition_time, bool initially_active = false)
      : transition_time_(transition_time > T(0) ? transition_time : T(0)),
        from_(initially_active ? T(1) : T(0)),
        to_(from_) {}

  void activate(T t) { start(t, T(1)); }
  void release(T t) { start(t, T(0)); }
  /// a(t); times before the last activate/release give the value the ramp started from.
  T value(T t) const {
    if (!(t > t0_)) return from_;
    if (!(transition_time_ > T(0)) || t - t0_ >= transition_time_) return to_;
    const T x = (t - t0_) / transition_time_;
    const T s = x * x * (T(3) - T(2) * x);
    return from_ + (to_ - from_) * s;
  }
  /// Largest |da/dt| of any ramp: 1.5 / transition_time (infinite for a step).
  T max_rate() const { return transition_time_ > T(0) ? T(1.5) / transition_time_ : T(1e30); }
  T transition_time() const { return transition_time_; }

 private:
  void start(T t, T target) {
    from_ = value(t);
    to_ = target;
    t0_ = t;
  }
  T transition_time_ = T(0);
  T from_ = T(0);
  T to_ = T(0);
  T t0_ = T(0);
};

}  // namespace hqpctl::wbc
