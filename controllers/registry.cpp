#include "controllers/registry.hpp"

#include "controllers/lqr/lqr.hpp"
#include "lqr_default_yaml.hpp"

namespace ipbench {

std::vector<ControllerFactory> builtin_controllers() {
  return {
      {"lqr", "LQR state feedback (CARE via SLICOT) on a steady-state Kalman estimate [Kumar & Jerome 2013]",
       lqr_default_yaml, "controllers/lqr/default.yaml",
       [] { return ControllerPtr(new controllers::LqrController()); }},
  };
}

}  // namespace ipbench
