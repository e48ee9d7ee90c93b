#pragma once
// The explicit list of built-in controllers (no static-initialisation registration).
#include <vector>

#include "api/controller.hpp"

namespace ipbench {

/// Built-in controllers, in the order `ipbench list` prints them.
std::vector<ControllerFactory> builtin_controllers();

}  // namespace ipbench
