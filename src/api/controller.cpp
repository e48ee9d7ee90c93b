// Anchors the API library; the interface itself is header-only.
#include "api/controller.hpp"
#include "api/plugin.hpp"

namespace ipbench {
static_assert(IPBENCH_PLUGIN_ABI_VERSION == 1u, "bump the entry symbol name with the ABI version");
}  // namespace ipbench
