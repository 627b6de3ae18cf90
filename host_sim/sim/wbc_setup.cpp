#include "host_sim/sim/wbc_setup.h"

namespace hqpctl::sim {

std::unique_ptr<WbcSetup> make_wbc_setup(const std::vector<double>& /*stand_q*/, double /*stand_height*/,
                                         std::string* error) {
  *error = "the whole-body controller is not built yet: use --controller pd";
  return nullptr;
}

}  // namespace hqpctl::sim
