// A plugin of the retired C++ ABI 1: it exports only ipbench_plugin_entry_v1 (whose table handed a C++
// ipbench::Controller* across). The harness refuses it without calling it.
extern "C" __attribute__((visibility("default"))) const void* ipbench_plugin_entry_v1() {
  static const int table_of_abi_1 = 1;
  return &table_of_abi_1;
}
