#pragma once
// Loads out-of-tree controllers from shared libraries through the plain-C plugin ABI (api/ipbench_plugin.h).
#include <string>

#include "api/controller.hpp"

namespace ipbench::host {

/// Checks the library's first load in a forked worker (once per file content and path in this process: a plugin
/// whose constructor aborts or whose entry point is not a function costs only that worker), then dlopen()s it, reads its entry point's table (ABI major first), and returns a factory whose controllers
/// adapt the C table to ipbench::Controller. Throws ConfigError "PATH: ..." (one line) when the file is missing,
/// lacks the entry point, only has the old C++ ABI 1 entry point, reports another ABI major, or its table is
/// malformed. The library stays loaded for the life of the process.
/// The plugin's crash, hang (10 s) or exhaustion while loading is a ConfigError "PATH: the plugin crashed while loading
/// (...)". The SHA-256 of the file as loaded is kept (loaded_plugin_sha256).
ControllerFactory load_plugin(const std::string& path);

/// The SHA-256 of a file's bytes as 64 lowercase hex digits; ConfigError "PATH: cannot read the file: ..." otherwise.
std::string file_sha256(const std::string& path);

/// The SHA-256 of the plugin file this process last loaded from `path` (as load_plugin was given it); "" if none.
std::string loaded_plugin_sha256(const std::string& path);

}  // namespace ipbench::host
