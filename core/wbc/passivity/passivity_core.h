#pragma once
// The size-erased part of the passivity-based balancing controller (compiled once per scalar in
// passivity_core.cpp): from q, v and the references it runs core/model (FK, CRBA, CoM and its
// Jacobian), changes coordinates to the CoM base nu = (xdot_c, omega_c, qdot), writes every
// task's rows in nu, the compliance wrenches, the null-space bases Z_l of the augmented
// Jacobians, and the two pieces of Xi the distribution QP needs:
//   xi_bal  = J_bal^T                       (6+n) x m_bal   (level 0: N_1 = I)
//   xi_rest = sum_{l >= 1} N_l J_l^T F_l    (6+n)           (the compliance wrenches, mapped)
// Derivation: README.md in this folder.
#include <cstdint>

#include "core/model/data.h"
#include "core/wbc/passivity/passivity_config.h"

namespace hqpctl::wbc::passivity {

enum class PassivityStatus : std::uint8_t {
  kOk = 0,
  kNotConfigured = 1,       ///< no valid hierarchy / contacts set yet
  kInvalidInput = 2,        ///< NaN/Inf in q, v or references, bad frame index, bad hierarchy
  kCapacityExceeded = 3,    ///< more contacts / interaction tasks / rows than the storage holds
  kModelFailed = 4,         ///< core/model returned an error (e.g. zero quaternion)
  kSingular = 5,            ///< Z_l M Z_l^T not positive definite (cannot happen with M > 0)
  kDistributionFailed = 6,  ///< the balancing-wrench QP (5)-(7) gave no solution
};
const char* to_string(PassivityStatus s);

/// Rows a balancing contact of the contract's ContactKind (values 0 point, 1 surface, 2 normal)
/// contributes: selection of the frame's local [lin; ang] Jacobian rows.
constexpr int contact_rows(std::uint8_t kind) { return kind == 0 ? 3 : (kind == 1 ? 6 : (kind == 2 ? 1 : 0)); }

/// Workspace (pointers into the typed controller's fixed-size storage; sizes in comments).
template <class T>
struct CoreWorkspace {
  int nv = 0;        ///< 6 + n
  int max_rows = 0;  ///< capacity of one level's stacked rows
  int max_bal = 0;   ///< capacity of m_bal
  T* Jf;             ///< 6 x nv  col-major: frame Jacobian scratch
  T* Mnu;            ///< nv x nv col-major: M in CoM-base coordinates
  T* rows;           ///< max_rows x nv row-major: the current level's rows in nu
  T* wrench;         ///< max_rows: the current level's compliance wrench
  T* row_scale;      ///< max_rows
  T* B;              ///< max_rows x nv row-major: J_l Z_l^T (LQ in place)
  T* lq_tau;         ///< nv
  int* lq_perm;      ///< max_rows
  T* lq_work;        ///< max_rows
  T* Zt;             ///< kMaxLevels blocks of nv x nv row-major: Z_l^T (nv x k_l, ld nv)
  T* MZ;             ///< kMaxLevels blocks of nv x nv row-major: M_nu Z_l^T
  T* L;              ///< kMaxLevels blocks of nv x nv col-major: Cholesky of Z_l M_nu Z_l^T
  T* xi_bal;         ///< nv x max_bal col-major
  T* xi_rest;        ///< nv
  T* nu;             ///< nv: CoM-base velocity
  T* pose;           ///< nv - 6: posture compliance torques tau_pose^cpl
  T* tmp;            ///< 3 nv scratch
};

/// What one step needs besides the model. Balancing contacts are the ENGAGED ones only
/// (activation > 0); kind uses the contract's ContactKind values.
template <class T>
struct CoreInput {
  const T* q = nullptr;  ///< nq (core/model coordinates)
  const T* v = nullptr;  ///< nv
  int num_contacts = 0;
  const int* contact_frame = nullptr;
  const std::uint8_t* contact_kind = nullptr;
  int num_interactions = 0;
  const InteractionSpec<T>* interactions = nullptr;
  const CartesianReference<T>* interaction_refs = nullptr;
  const CartesianReference<T>* com_ref = nullptr;
  const T* q_posture = nullptr;      ///< n desired joint angles
  const T* posture_scale = nullptr;  ///< n per-joint factors on posture_k/d (nullptr = 1)
  const PassivityOptions<T>* options = nullptr;
  Hierarchy hierarchy;
};

/// Per-step diagnostics of the assembly.
template <class T>
struct CoreInfo {
  int num_levels = 0;
  int level_rows[Hierarchy::kMaxLevels] = {0, 0, 0, 0};  ///< m_l (rows of J_l)
  int null_dim[Hierarchy::kMaxLevels] = {0, 0, 0, 0};    ///< k_l = dim null(J_{l-1}^aug), k_0 = nv
  int rank[Hierarchy::kMaxLevels] = {0, 0, 0, 0};        ///< rank of J_l restricted to null(J^aug_{l-1})
  int m_bal = 0;
  T com[3] = {T(0), T(0), T(0)};
  T com_wrench[6] = {T(0), T(0), T(0), T(0), T(0), T(0)};  ///< F_c^cpl
  T mass = T(0);
  T wrench_u[6] = {T(0), T(0), T(0), T(0), T(0), T(0)};  ///< m g0 (what Xi_u F must equal)
};

/// The assembly of one step (see file comment). On a non-Ok status the workspace is partial.
template <class T>
PassivityStatus assemble(const model::ModelView<T>& m, const model::DataView<T>& d, const CoreWorkspace<T>& ws,
                         const CoreInput<T>& in, CoreInfo<T>* info);

/// out = N_l w (nv vectors) with the projector of level l from the last assemble (l = 0: I).
template <class T>
void apply_projector(const CoreWorkspace<T>& ws, const CoreInfo<T>& info, int level, const T* w, T* out);

/// A row of a core/model Jacobian (in v = [v_base world; omega_base body; qdot]) mapped to the
/// CoM-base coordinates: out = j T^{-1}. Needs the Jcom and base rotation of the last FK.
template <class T>
void row_to_nu(const model::DataView<T>& d, int nv, const T* jv, T* out);

extern template PassivityStatus assemble(const model::ModelView<float>&, const model::DataView<float>&,
                                         const CoreWorkspace<float>&, const CoreInput<float>&, CoreInfo<float>*);
extern template PassivityStatus assemble(const model::ModelView<double>&, const model::DataView<double>&,
                                         const CoreWorkspace<double>&, const CoreInput<double>&, CoreInfo<double>*);
extern template void apply_projector(const CoreWorkspace<float>&, const CoreInfo<float>&, int, const float*, float*);
extern template void apply_projector(const CoreWorkspace<double>&, const CoreInfo<double>&, int, const double*,
                                     double*);
extern template void row_to_nu(const model::DataView<float>&, int, const float*, float*);
extern template void row_to_nu(const model::DataView<double>&, int, const double*, double*);

}  // namespace hqpctl::wbc::passivity
