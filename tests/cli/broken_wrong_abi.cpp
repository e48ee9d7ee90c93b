// A plugin of a future ABI major (3): the harness reads only the three leading fields every major keeps and
// refuses it before calling anything. What follows the header may have any layout in another major.
#include "api/ipbench_plugin.h"

namespace {
struct FutureTable {
  uint32_t struct_size, abi_major, abi_minor;
  double field_of_abi_3;
};
const FutureTable kTable{sizeof(FutureTable), IPBENCH_PLUGIN_ABI_MAJOR + 1, 0, 0.0};
}  // namespace

extern "C" IPBENCH_PLUGIN_EXPORT const ipbench_plugin* ipbench_plugin_entry(void) {
  return reinterpret_cast<const ipbench_plugin*>(&kTable);
}
