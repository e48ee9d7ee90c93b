// The controller interface is header-only but for the helpers below. (The plugin SDK, api/plugin.hpp, is a separate
// header-only layer over api/ipbench_plugin.h and is never included together with this interface.)
#include "api/controller.hpp"

namespace ipbench {

void require_cartpole_states(const ConfigBlock& block, const ControllerContext& context) {
  const auto n = context.plant.A.rows();
  bool cartpole = n == control::kStateSize && context.plant.A.cols() == n && context.plant.B.rows() == n &&
                  context.plant.B.cols() == 1;
  if (cartpole && !context.state_names.empty()) {
    cartpole = context.state_names.size() == control::kStateNames.size();
    for (std::size_t i = 0; cartpole && i < context.state_names.size(); ++i)
      cartpole = context.state_names[i] == control::kStateNames[i];
  }
  if (cartpole) return;
  std::string names;
  for (const auto& s : context.state_names) names += (names.empty() ? "" : ", ") + s;
  throw ConfigError(block.where("type") + ": this controller needs the 4-state cart-pole design model (x, x_dot, "
                    "theta, theta_dot); the scenario's has " + std::to_string(n) + " states" +
                    (names.empty() ? std::string() : " (" + names + ")"));
}

}  // namespace ipbench
