// Stub: the distribution QP is not implemented yet (build() reports kSolverFailed).
#include "core/wbc/balance/wrench_distribution.h"

namespace hqpctl::wbc {

const char* to_string(DistributionStatus s) {
  switch (s) {
    case DistributionStatus::kOk: return "ok";
    case DistributionStatus::kInvalidInput: return "invalid_input";
    case DistributionStatus::kCapacityExceeded: return "capacity_exceeded";
    case DistributionStatus::kInfeasible: return "infeasible";
    case DistributionStatus::kSolverFailed: return "solver_failed";
  }
  return "unknown";
}

template <class T>
ContactSpecStatus validate(const ContactSpec<T>& spec) {
  return contact_dim(spec.kind) == 0 ? ContactSpecStatus::kUnknownKind : ContactSpecStatus::kOk;
}

template <class T>
T torsion_coefficient(const ContactSpec<T>& spec) {
  return spec.mu_torsion;
}

template <class T>
int balancing_dim(const ContactSpec<T>* contacts, int num_contacts) {
  int m = 0;
  for (int k = 0; k < num_contacts; ++k) {
    const int d = contact_dim(contacts[k].kind);
    if (d == 0) return -1;
    m += d;
  }
  return m;
}

template <class T>
DistributionStatus WrenchDistributionCore<T>::build(const DistributionInput<T>&, qp::ProblemView<T>*,
                                                    qp::Matrices*) {
  return DistributionStatus::kSolverFailed;
}

template <class T>
DistributionStatus WrenchDistributionCore<T>::finish(qp::Status, const T*, T*) {
  return DistributionStatus::kSolverFailed;
}

template <class T>
void WrenchDistributionCore<T>::zero_output(T* f, int m) const {
  for (int i = 0; i < m; ++i) f[i] = T(0);
}

template class WrenchDistributionCore<float>;
template class WrenchDistributionCore<double>;
template ContactSpecStatus validate<float>(const ContactSpec<float>&);
template ContactSpecStatus validate<double>(const ContactSpec<double>&);
template float torsion_coefficient<float>(const ContactSpec<float>&);
template double torsion_coefficient<double>(const ContactSpec<double>&);
template int balancing_dim<float>(const ContactSpec<float>*, int);
template int balancing_dim<double>(const ContactSpec<double>*, int);

}  // namespace hqpctl::wbc
