#pragma once
// Versioned entry point of an out-of-tree controller plugin (a shared library).
//
// A plugin defines, with C linkage:
//   extern "C" const ipbench_plugin_v1* ipbench_plugin_entry_v1();
// The harness checks abi_version and the layout fingerprint before it calls anything else, so a plugin
// built against another ipbench is refused with a clear message instead of crashing.
#include <cstddef>
#include <cstdint>

#include "api/controller.hpp"

#define IPBENCH_PLUGIN_ABI_VERSION 1u
#define IPBENCH_PLUGIN_ENTRY_SYMBOL "ipbench_plugin_entry_v1"

namespace ipbench {
/// Sizes of the types that cross the plugin boundary; a mismatch means incompatible headers.
inline constexpr std::uint64_t plugin_layout_fingerprint() {
  return (static_cast<std::uint64_t>(sizeof(StepInput)) << 48) ^
         (static_cast<std::uint64_t>(sizeof(ControllerContext)) << 32) ^
         (static_cast<std::uint64_t>(sizeof(DesignReport)) << 16) ^ static_cast<std::uint64_t>(sizeof(ConfigBlock));
}
}  // namespace ipbench

extern "C" {
/// Table a plugin returns; all strings static. create() returns a new controller owned by the caller
/// (deleted through destroy()).
struct ipbench_plugin_v1 {
  std::uint32_t abi_version;           ///< must equal IPBENCH_PLUGIN_ABI_VERSION
  std::uint64_t layout_fingerprint;    ///< must equal ipbench::plugin_layout_fingerprint()
  const char* ipbench_version;         ///< IPBENCH_VERSION_STRING the plugin was built against
  const char* controller_name;         ///< registered name, e.g. "my_pd"
  const char* description;             ///< one line
  const char* default_yaml;            ///< defaults of its YAML block
  ipbench::Controller* (*create)();
  void (*destroy)(ipbench::Controller*);
};
typedef const ipbench_plugin_v1* (*ipbench_plugin_entry_v1_fn)();
}

/// Defines the entry point for ControllerType (default-constructible). Use once per plugin library.
#define IPBENCH_DEFINE_PLUGIN(ControllerType, name, description, default_yaml)                            \
  extern "C" __attribute__((visibility("default"))) const ipbench_plugin_v1* ipbench_plugin_entry_v1() { \
    static const ipbench_plugin_v1 table{                                                                  \
        IPBENCH_PLUGIN_ABI_VERSION,                                                                        \
        ipbench::plugin_layout_fingerprint(),                                                              \
        IPBENCH_VERSION_STRING,                                                                            \
        name,                                                                                              \
        description,                                                                                       \
        default_yaml,                                                                                      \
        []() -> ipbench::Controller* { return new ControllerType(); },                                     \
        [](ipbench::Controller* c) { delete c; }};                                                         \
    return &table;                                                                                         \
  }
