# An out-of-tree ipbench controller in plain C11: built against an installed ipbench with find_package(ipbench).
# It needs only the plugin SDK's header api/ipbench_plugin.h (the target ipbench::plugin_sdk) and libm.
cmake_minimum_required(VERSION 3.25)
project(ipbench_example_c_plugin LANGUAGES C)
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
find_package(ipbench 0.1 REQUIRED)
add_library(pole_placement_c_plugin MODULE pole_placement.c)
target_link_libraries(pole_placement_c_plugin PRIVATE ipbench::plugin_sdk m)
# Export only the entry point (IPBENCH_PLUGIN_EXPORT marks it visible).
set_target_properties(pole_placement_c_plugin PROPERTIES C_VISIBILITY_PRESET hidden)
