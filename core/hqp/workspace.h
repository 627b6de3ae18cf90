#pragma once
// Size-erased workspace of the cascade: pointers into storage owned by HqpSolver<T, ...> plus
// the capacities. hqp_core.cpp is compiled once per scalar over this.
#include <cstdint>

#include "core/hqp/level_result.h"
#include "core/qp/status.h"

namespace hqpctl::hqp {

/// State of an inequality row in the cascade.
enum class RowState : std::uint8_t {
  kFree = 0,        ///< an inequality of the level QPs below its own level
  kFixed = 1,       ///< its slack was nonzero: an equality (eliminated) for every lower level
  kNewlyFixed = 2,  ///< fixed by the level being finished, not yet eliminated
};

/// What the cascade of the last hierarchical solve decided for one level from the matrices
/// alone (given the rows its slacks fixed): where its columns sit in Z, the size and rank of
/// its factor (rows [e0, e1) of Workspace::F). A solve told the matrices are unchanged
/// (Matrices::kUnchanged) reuses it instead of projecting and factoring again.
struct LevelGeometry {
  int e0 = 0, e1 = 0;  ///< equality rows of the level
  int i0 = 0, i1 = 0;  ///< inequality rows of the level
  int off = 0;         ///< first column of the level's freedom in Z (columns before: dropped)
  int k = 0;           ///< columns of that freedom on entry
  int r = 0;           ///< rank of its equalities in that freedom
  int off_next = 0;    ///< first column left for the next level (after its fixed rows)
  bool rank_deficient = false;
};

template <typename T>
struct Workspace {
  int nx_max = 0;  ///< variables
  int nl_max = 0;  ///< levels
  int me_max = 0;  ///< equality rows (all levels)
  int mi_max = 0;  ///< inequality rows (all levels)
  int nq_max = 0;  ///< QP variables = nx_max + mi_max (z and one slack per row)

  /// nx_max x nx_max, row-major, orthogonal: level p's freedom is columns [off_p, nx) (a
  /// level's range columns and its fixed rows' are never overwritten, only skipped).
  T* Z = nullptr;
  T* F = nullptr;                ///< me_max x nx_max: factor of level p's equalities in rows [e0, e1)
  T* ftau = nullptr;             ///< me_max: its reflector factors (from e0)
  T* fscale = nullptr;           ///< me_max: its row scales sqrt(w) |a_i| (original row order, from e0)
  int* fperm = nullptr;          ///< me_max: its row pivoting (from e0)
  LevelGeometry* geo = nullptr;  ///< nl_max
  int* fixed_by = nullptr;       ///< mi_max: level whose slack fixed the row, -1 = none
  T* x = nullptr;                ///< nx_max: current point x_p
  T* xc = nullptr;               ///< nx_max: least-squares candidate
  T* y = nullptr;                ///< nx_max: rotated least-squares coordinates
  T* M = nullptr;                ///< (me_max + mi_max) x nx_max: rows being factorized
  T* row_scale = nullptr;        ///< me_max + mi_max
  T* rhs = nullptr;              ///< me_max + mi_max
  int* perm = nullptr;           ///< me_max + mi_max
  T* tau = nullptr;              ///< nx_max
  T* lq_work = nullptr;          ///< (me_max + mi_max) * (nx_max + 1)
  T* G = nullptr;                ///< (me_max + mi_max) x nx_max: objective rows of the polish step
  T* rhs2 = nullptr;             ///< me_max + mi_max
  T* ref_scale = nullptr;        ///< me_max + mi_max: original-row scales of the polish's objective rows
  T* tau2 = nullptr;             ///< nx_max
  int* perm2 = nullptr;          ///< me_max + mi_max
  T* d = nullptr;                ///< nx_max: polished step in null-space coordinates
  T* xalt = nullptr;             ///< nx_max: polished candidate
  T* xqp = nullptr;              ///< nx_max: a slack QP's point, checked before it becomes x
  T* delta = nullptr;            ///< nx_max: a candidate's step from x (the equality check)
  T* CZ = nullptr;               ///< mi_max x nx_max: C_i Z (same columns as Z) for the level QPs
  T* c_norm = nullptr;           ///< mi_max: |C_i| (validate; reference of the rank decisions on them)
  T* g = nullptr;                ///< mi_max: C_i x (candidate)
  T* gx = nullptr;               ///< mi_max: C_i x of the verified feasibility-QP point
  T* elo = nullptr;              ///< mi_max: effective bounds of solved levels' rows (slack-relaxed)
  T* ehi = nullptr;              ///< mi_max
  RowState* fixed = nullptr;     ///< mi_max
  int* qp_row = nullptr;         ///< mi_max: pool row of each QP row
  int* act_row = nullptr;        ///< mi_max: QP row of each active higher row in the polish
  // QP problem buffers
  T* P = nullptr;  ///< nq_max x nq_max
  T* q = nullptr;  ///< nq_max
  T* A = nullptr;  ///< mi_max x nq_max
  T* l = nullptr;  ///< mi_max
  T* u = nullptr;  ///< mi_max
  // warm start: one slot per level and QP kind (feasibility 2p, slack 2p+1), +1 weighted QP;
  // ws_path[2p] also remembers the path level p took last time
  qp::ActiveState* ws = nullptr;     ///< (2 nl_max + 1) x mi_max
  int* ws_m = nullptr;               ///< 2 nl_max + 1: rows of the stored working set (-1 = none)
  int* ws_n = nullptr;               ///< 2 nl_max + 1: variables of the QP it belongs to
  LevelPath* ws_path = nullptr;      ///< 2 nl_max + 1: path whose QP the working set belongs to
  LevelResult<T>* levels = nullptr;  ///< nl_max
};

}  // namespace hqpctl::hqp
