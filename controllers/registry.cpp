#include "controllers/registry.hpp"

#include "controllers/hinf/hinf.hpp"
#include "controllers/lqr/lqr.hpp"
#include "hinf_default_yaml.hpp"
#include "lqr_default_yaml.hpp"

namespace ipbench {

std::vector<ControllerFactory> builtin_controllers() {
  return {
      {"lqr", "LQR state feedback (CARE via SLICOT) on a steady-state Kalman estimate [Kumar & Jerome 2013]",
       lqr_default_yaml, "controllers/lqr/default.yaml",
       [] { return ControllerPtr(new controllers::LqrController()); }},
      {"hinf", "H-infinity output feedback (SLICOT SB10FD, gamma iteration) [Lambrechts et al. 1993]",
       hinf_default_yaml, "controllers/hinf/default.yaml",
       [] { return ControllerPtr(new controllers::HinfController()); }},
  };
}

}  // namespace ipbench
