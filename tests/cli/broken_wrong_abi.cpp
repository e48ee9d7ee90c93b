// A plugin that claims a future ABI version: the harness must refuse it before calling anything.
#include "api/plugin.hpp"

extern "C" __attribute__((visibility("default"))) const ipbench_plugin_v1* ipbench_plugin_entry_v1() {
  static const ipbench_plugin_v1 table{IPBENCH_PLUGIN_ABI_VERSION + 1, 0, "99.0.0", "future", "", "", nullptr, nullptr};
  return &table;
}
