// Anchors the API library; the interface itself is header-only. (The plugin SDK, api/plugin.hpp, is a separate
// header-only layer over api/ipbench_plugin.h and is never included together with this interface.)
#include "api/controller.hpp"
