#include "controllers/registry.hpp"

#include "blqg_default_yaml.hpp"
#include "controllers/blqg/blqg.hpp"
#include "controllers/fsmc/fsmc.hpp"
#include "controllers/fuzzy/fuzzy.hpp"
#include "controllers/hinf/hinf.hpp"
#include "controllers/kfmpc/kfmpc.hpp"
#include "controllers/lqr/lqr.hpp"
#include "controllers/pid/pid.hpp"
#include "controllers/smc/smc.hpp"
#include "fsmc_default_yaml.hpp"
#include "fuzzy_default_yaml.hpp"
#include "hinf_default_yaml.hpp"
#include "kfmpc_default_yaml.hpp"
#include "lqr_default_yaml.hpp"
#include "pid_default_yaml.hpp"
#include "smc_default_yaml.hpp"

namespace ipbench {

std::vector<ControllerFactory> builtin_controllers() {
  return {
      {"lqr", "LQR state feedback (CARE via SLICOT) on a steady-state Kalman estimate [Kumar & Jerome 2013]",
       lqr_default_yaml, "controllers/lqr/default.yaml",
       [] { return ControllerPtr(new controllers::LqrController()); },
       {/*reads_true_state=*/true}},  // with ideal_full_state: true
      {"pid", "PID on theta with a cart-position cascade, filtered derivatives, anti-windup [Ghosh et al. 2012]",
       pid_default_yaml, "controllers/pid/default.yaml",
       [] { return ControllerPtr(new controllers::PidController()); }},
      {"fuzzy", "fuzzy PD on theta and on the cart position, fuzzylite rule base [Magana & Holzapfel 1998]",
       fuzzy_default_yaml, "controllers/fuzzy/default.yaml",
       [] { return ControllerPtr(new controllers::FuzzyController()); }},
      {"fsmc", "fuzzy sliding mode: fuzzy-scheduled, adapted switching gain on a Kalman estimate [Chen & Chen 1998]",
       fsmc_default_yaml, "controllers/fsmc/default.yaml",
       [] { return ControllerPtr(new controllers::FsmcController()); }},
      {"hinf", "H-infinity output feedback (SLICOT SB10FD, gamma iteration) [Lambrechts et al. 1993]",
       hinf_default_yaml, "controllers/hinf/default.yaml",
       [] { return ControllerPtr(new controllers::HinfController()); }},
      {"smc", "Sliding mode on (x, x_dot, theta, theta_dot): equivalent control, reaching law, boundary layer "
       "[Wai & Chang 2006; Irfan et al. 2018]",
       smc_default_yaml, "controllers/smc/default.yaml",
       [] { return ControllerPtr(new controllers::SmcController()); }},
      {"blqg", "Backstepping LQG: Kalman filter, LQR outer loop, integrator backstepping through the pendulum "
       "[Patra et al. 2019]",
       blqg_default_yaml, "controllers/blqg/default.yaml",
       [] { return ControllerPtr(new controllers::BlqgController()); }},
      {"kfmpc",
       "Kalman-filter continuous-time Laguerre MPC of the seed paper [Patra 2020; Wang 2009 ch. 6-8], with "
       "exponential weighting, Hildreth-QP constraints and cart tracking",
       kfmpc_default_yaml, "controllers/kfmpc/default.yaml",
       [] { return ControllerPtr(new controllers::KfmpcController()); },
       {/*reads_true_state=*/true}},  // with ideal_full_state: true
  };
}

}  // namespace ipbench
