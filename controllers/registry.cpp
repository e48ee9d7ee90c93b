#include "controllers/registry.hpp"

#include "controllers/kfmpc/kfmpc.hpp"
#include "controllers/lqr/lqr.hpp"
#include "kfmpc_default_yaml.hpp"
#include "lqr_default_yaml.hpp"

namespace ipbench {

std::vector<ControllerFactory> builtin_controllers() {
  return {
      {"lqr", "LQR state feedback (CARE via SLICOT) on a steady-state Kalman estimate [Kumar & Jerome 2013]",
       lqr_default_yaml, "controllers/lqr/default.yaml",
       [] { return ControllerPtr(new controllers::LqrController()); }},
      {"kfmpc",
       "Kalman-filter continuous-time Laguerre MPC of the seed paper [Patra 2020; Wang 2009 ch. 6-8], with "
       "exponential weighting, Hildreth-QP constraints and cart tracking",
       kfmpc_default_yaml, "controllers/kfmpc/default.yaml",
       [] { return ControllerPtr(new controllers::KfmpcController()); }},
  };
}

}  // namespace ipbench
