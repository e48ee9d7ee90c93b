#pragma once
// Loads out-of-tree controllers from shared libraries through the plain-C plugin ABI (api/ipbench_plugin.h).
#include <string>

#include "api/controller.hpp"

namespace ipbench::host {

/// dlopen()s the library, reads its entry point's table (ABI major first), and returns a factory whose controllers
/// adapt the C table to ipbench::Controller. Throws ConfigError "PATH: ..." (one line) when the file is missing,
/// lacks the entry point, only has the old C++ ABI 1 entry point, reports another ABI major, or its table is
/// malformed. The library stays loaded for the life of the process.
ControllerFactory load_plugin(const std::string& path);

}  // namespace ipbench::host
