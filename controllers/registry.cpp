#include "controllers/registry.hpp"

#include "controllers/lqr/lqr.hpp"
#include "controllers/fsmc/fsmc.hpp"
#include "controllers/fuzzy/fuzzy.hpp"
#include "controllers/pid/pid.hpp"
#include "fsmc_default_yaml.hpp"
#include "fuzzy_default_yaml.hpp"
#include "lqr_default_yaml.hpp"
#include "pid_default_yaml.hpp"

namespace ipbench {

std::vector<ControllerFactory> builtin_controllers() {
  return {
      {"lqr", "LQR state feedback (CARE via SLICOT) on a steady-state Kalman estimate [Kumar & Jerome 2013]",
       lqr_default_yaml, "controllers/lqr/default.yaml",
       [] { return ControllerPtr(new controllers::LqrController()); }},
      {"pid", "PID on theta with a cart-position cascade, filtered derivatives, anti-windup [Ghosh et al. 2012]",
       pid_default_yaml, "controllers/pid/default.yaml",
       [] { return ControllerPtr(new controllers::PidController()); }},
      {"fuzzy", "fuzzy PD on theta and on the cart position, fuzzylite rule base [Magana & Holzapfel 1998]",
       fuzzy_default_yaml, "controllers/fuzzy/default.yaml",
       [] { return ControllerPtr(new controllers::FuzzyController()); }},
      {"fsmc", "fuzzy sliding mode: fuzzy-scheduled, adapted switching gain on a Kalman estimate [Chen & Chen 1998]",
       fsmc_default_yaml, "controllers/fsmc/default.yaml",
       [] { return ControllerPtr(new controllers::FsmcController()); }},
  };
}

}  // namespace ipbench
