#pragma once
// A continuous-time model  x' = f(x, u)  as the MPC's linearization sees it: the user's f and,
// optionally, its Jacobians (otherwise central differences are taken). An interface with a
// protected destructor: implementations live in static storage or as members, never on the
// heap, and are called through one indirect call per evaluation.
namespace hqpctl::mpc {

template <typename T>
class NonlinearModel {
 public:
  virtual int num_states() const = 0;
  virtual int num_inputs() const = 0;
  /// xdot = f(x, u).
  virtual void f(const T* x, const T* u, T* xdot) const = 0;
  /// fx = df/dx (nx x nx, row-major, leading dimension ldx), fu = df/du (nx x nu, ldu).
  /// Return false when not provided: the caller then differentiates numerically.
  virtual bool jacobians(const T* x, const T* u, T* fx, int ldx, T* fu, int ldu) const {
    (void)x;
    (void)u;
    (void)fx;
    (void)ldx;
    (void)fu;
    (void)ldu;
    return false;
  }

 protected:
  ~NonlinearModel() = default;
};

}  // namespace hqpctl::mpc
