// A plugin of the current ABI whose table lacks a required function (compute): refused when loaded, not when the
// first run would call it.
#include "api/ipbench_plugin.h"

extern "C" IPBENCH_PLUGIN_EXPORT const ipbench_plugin* ipbench_plugin_entry(void) {
  static ipbench_plugin table{};
  table.struct_size = sizeof(ipbench_plugin);
  table.abi_major = IPBENCH_PLUGIN_ABI_MAJOR;
  table.abi_minor = IPBENCH_PLUGIN_ABI_MINOR;
  table.name = "malformed";
  table.create = []() -> void* { return nullptr; };
  table.destroy = [](void*) {};
  table.configure = [](void*, const char*, const ipbench_host_config*, ipbench_config_block*,
                       const ipbench_controller_context*, char*, size_t) -> ipbench_status { return IPBENCH_STATUS_OK; };
  table.reset = [](void*) -> ipbench_status { return IPBENCH_STATUS_OK; };
  table.design_report = [](void*, char*, size_t, size_t*) -> ipbench_status { return IPBENCH_STATUS_OK; };
  table.last_error = [](void*) -> const char* { return ""; };
  return &table;  // compute left null
}
