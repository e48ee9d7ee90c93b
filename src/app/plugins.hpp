#pragma once
// Loads out-of-tree controllers from shared libraries through their versioned entry point.
#include <string>

#include "api/controller.hpp"

namespace ipbench::app {

/// dlopen()s the library, checks the ABI version, layout fingerprint and ipbench version, and returns its
/// factory. Throws ConfigError "PATH: ..." when the file is missing, lacks the entry point or is incompatible.
/// The library stays loaded for the life of the process.
ControllerFactory load_plugin(const std::string& path);

}  // namespace ipbench::app
