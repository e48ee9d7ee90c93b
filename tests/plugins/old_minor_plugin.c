/* The C example as a plugin built against plugin ABI 2.0: its table ends at last_error (no capabilities) and it
 * claims minor 0. ipbench 2.1 loads it, runs it on the 4-state cart-pole and refuses it, in one line, a design
 * model of another size (a 2.0 plugin reads only the fixed 4-state fields of the context). */
#define ipbench_plugin_entry example_plugin_entry
#include "../../examples/plugin_c/pole_placement.c"
#undef ipbench_plugin_entry

IPBENCH_PLUGIN_EXPORT const ipbench_plugin* ipbench_plugin_entry(void);

IPBENCH_PLUGIN_EXPORT const ipbench_plugin* ipbench_plugin_entry(void) {
  static ipbench_plugin table;
  table = *example_plugin_entry();
  table.struct_size = (uint32_t)(offsetof(ipbench_plugin, last_error) + sizeof table.last_error);
  table.abi_minor = 0;
  table.name = "pole_placement_c_2_0";
  table.capabilities = 0xffffffffu; /* beyond its struct_size: the host must not read it */
  return &table;
}
