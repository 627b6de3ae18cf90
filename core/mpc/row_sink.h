#pragma once
// The rows of a priority stack behind a small interface, so task builders compiled once per
// scalar need not know the capacities of the hqp::Stack they fill (one indirect call per row).
namespace hqpctl::mpc {

template <typename T>
class RowSink {
 public:
  /// Opens a new, lower-priority level; -1 when the capacity of levels is used up.
  virtual int add_level() = 0;
  /// sqrt(weight) (a z - b) = v: the zeroed row a to fill, or nullptr when the pool is full.
  virtual T* add_equality(T b, T weight) = 0;
  /// lo <= c z - w <= hi (slack weight): the zeroed row c, or nullptr when full.
  virtual T* add_inequality(T lo, T hi, T weight) = 0;

 protected:
  ~RowSink() = default;
};

/// Adapter for hqp::Stack<T, ...> (or anything with the same members).
template <typename Stack>
class StackSink final : public RowSink<typename Stack::Scalar> {
  using T = typename Stack::Scalar;

 public:
  explicit StackSink(Stack& s) : s_(&s) {}
  int add_level() override { return s_->add_level(); }
  T* add_equality(T b, T weight) override { return s_->add_equality(b, weight); }
  T* add_inequality(T lo, T hi, T weight) override { return s_->add_inequality(lo, hi, weight); }

 private:
  Stack* s_;
};

}  // namespace hqpctl::mpc
