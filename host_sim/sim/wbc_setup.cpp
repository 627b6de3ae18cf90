#include "host_sim/sim/wbc_setup.h"

#if HQPCTL_HAVE_WBC
#include "firmware/control_loop/wbc_stand_controller.h"
#endif

namespace hqpctl::sim {

#if HQPCTL_HAVE_WBC
namespace {
class WbcSetupImpl final : public WbcSetup {
 public:
  explicit WbcSetupImpl(const firmware::WbcStandOptions<double>& o) : c_(o) {}
  firmware::Controller<double>* controller() override { return &c_; }
  bool estimated_base(firmware::BaseMeasurement<double>* out) const override {
    if (c_.estimator_status() != estimation::EstimatorStatus::kOk) return false;
    *out = c_.estimated_base();
    return true;
  }

 private:
  firmware::WbcStandController<double> c_;
};
}  // namespace

std::unique_ptr<WbcSetup> make_wbc_setup(const std::vector<double>& stand_q, double stand_height, std::string* error,
                                         double estimator_ground_height) {
  if (stand_q.size() != static_cast<std::size_t>(firmware::kNumJoints)) {
    *error = "the whole-body controller needs 12 joints";
    return nullptr;
  }
  firmware::WbcStandOptions<double> o;
  for (std::size_t j = 0; j < stand_q.size(); ++j) o.stand_q[j] = stand_q[j];
  o.stand_height = stand_height;
  o.estimate_base = estimator_ground_height >= 0.0;
  o.estimator.ground_height = estimator_ground_height;
  return std::make_unique<WbcSetupImpl>(o);
}
#else
std::unique_ptr<WbcSetup> make_wbc_setup(const std::vector<double>&, double, std::string* error, double) {
  *error = "this build has no whole-body controller (core/wbc): use --controller pd";
  return nullptr;
}
#endif

}  // namespace hqpctl::sim
