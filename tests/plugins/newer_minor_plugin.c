/* The C example as a plugin of a newer minor ABI version (this SDK's minor + 7) whose table has a field appended: an
 * ipbench of the older minor loads it and reads only the fields it knows, as the ABI promises within a major. */
#define ipbench_plugin_entry example_plugin_entry
#include "../../examples/plugin_c/pole_placement.c"
#undef ipbench_plugin_entry

typedef struct table_2_7 {
  ipbench_plugin v2_0;
  double appended_in_2_7; /* unknown to the host */
} table_2_7;

IPBENCH_PLUGIN_EXPORT const ipbench_plugin* ipbench_plugin_entry(void);

IPBENCH_PLUGIN_EXPORT const ipbench_plugin* ipbench_plugin_entry(void) {
  static table_2_7 table;
  table.v2_0 = *example_plugin_entry();
  table.v2_0.struct_size = sizeof table;
  table.v2_0.abi_minor = IPBENCH_PLUGIN_ABI_MINOR + 7;
  table.v2_0.name = "pole_placement_c_2_7";
  table.appended_in_2_7 = 42.0;
  return &table.v2_0;
}
