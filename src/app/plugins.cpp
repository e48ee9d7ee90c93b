#include "app/plugins.hpp"

#include <dlfcn.h>

#include <filesystem>

#include "api/plugin.hpp"

namespace ipbench::app {

ControllerFactory load_plugin(const std::string& path) {
  if (!std::filesystem::exists(path)) throw ConfigError(path + ": plugin file not found");
  void* handle = dlopen(std::filesystem::absolute(path).c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) throw ConfigError(path + ": cannot load plugin: " + dlerror());
  auto entry = reinterpret_cast<ipbench_plugin_entry_v1_fn>(dlsym(handle, IPBENCH_PLUGIN_ENTRY_SYMBOL));
  if (!entry)
    throw ConfigError(path + ": not an ipbench plugin: no entry point '" IPBENCH_PLUGIN_ENTRY_SYMBOL
                      "' (define it with IPBENCH_DEFINE_PLUGIN)");
  const ipbench_plugin_v1* table = entry();
  if (!table) throw ConfigError(path + ": plugin entry point returned null");
  if (table->abi_version != IPBENCH_PLUGIN_ABI_VERSION)
    throw ConfigError(path + ": plugin ABI version " + std::to_string(table->abi_version) + ", expected " +
                      std::to_string(IPBENCH_PLUGIN_ABI_VERSION) + "; rebuild it against this ipbench");
  if (table->layout_fingerprint != plugin_layout_fingerprint())
    throw ConfigError(path + ": plugin was built against different ipbench headers (layout fingerprint mismatch); "
                      "rebuild it against ipbench " IPBENCH_VERSION_STRING);
  const std::string built_for = table->ipbench_version ? table->ipbench_version : "";
  if (built_for != IPBENCH_VERSION_STRING)
    throw ConfigError(path + ": plugin was built for ipbench " + built_for + ", this is " IPBENCH_VERSION_STRING);
  if (!table->controller_name || !*table->controller_name || !table->create || !table->destroy)
    throw ConfigError(path + ": plugin table lacks a controller name or its create/destroy functions");
  ControllerFactory f;
  f.name = table->controller_name;
  f.description = table->description ? table->description : "";
  f.default_yaml = table->default_yaml ? table->default_yaml : "";
  f.default_source = path;
  f.create = [table]() {
    // The plugin's own destroy() frees what its create() allocated (its allocator, its destructor).
    return std::unique_ptr<Controller, ControllerDeleter>(table->create(), ControllerDeleter{table->destroy});
  };
  return f;
}

}  // namespace ipbench::app
