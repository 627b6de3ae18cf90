#pragma once
// The whole-body controller behind firmware::Controller, configured for the bundled quadruped.
// Host only (it owns the controller on the heap; on the target it is a static object).
#include <memory>
#include <string>
#include <vector>

#include "firmware/control_loop/controller.h"

namespace hqpctl::sim {

class WbcSetup {
 public:
  virtual ~WbcSetup() = default;
  virtual firmware::Controller<double>* controller() = 0;
};

// Null (and *error set) when the WBC cannot be built for this model.
std::unique_ptr<WbcSetup> make_wbc_setup(const std::vector<double>& stand_q, double stand_height, std::string* error);

}  // namespace hqpctl::sim
