#pragma once
// The whole-body controller behind firmware::Controller, configured for the bundled quadruped.
// Host only (it owns the controller on the heap; on the target it is a static object).
#include <memory>
#include <string>
#include <vector>

#include "firmware/control_loop/controller.h"
#include "firmware/control_loop/robot_state.h"

namespace hqpctl::sim {

class WbcSetup {
 public:
  virtual ~WbcSetup() = default;
  virtual firmware::Controller<double>* controller() = 0;
  // With the estimator: the base state the controller ran on in its last step.
  virtual bool estimated_base(firmware::BaseMeasurement<double>* out) const = 0;
};

// Null (and *error set) when the WBC cannot be built for this model. ground_height >= 0: the
// controller estimates the base (core/estimation) from the IMU sensor and the legs; the feet's
// points rest at that height on the ground.
std::unique_ptr<WbcSetup> make_wbc_setup(const std::vector<double>& stand_q, double stand_height, std::string* error,
                                         double estimator_ground_height = -1.0);

}  // namespace hqpctl::sim
