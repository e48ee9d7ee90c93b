# An out-of-tree ipbench controller in C++: built against an installed ipbench with find_package(ipbench).
# It needs only the header-only plugin SDK (the target ipbench::plugin_sdk: api/plugin.hpp over the C ABI, and
# Eigen); nothing of ipbench is linked, so any C++20 compiler and standard-library mode will do.
cmake_minimum_required(VERSION 3.25)
project(ipbench_example_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(ipbench 0.1 REQUIRED)
add_library(pole_placement_plugin MODULE pole_placement.cpp)
target_link_libraries(pole_placement_plugin PRIVATE ipbench::plugin_sdk)
# Export only the entry point (IPBENCH_DEFINE_PLUGIN marks it visible): nothing else of the plugin can clash.
set_target_properties(pole_placement_plugin PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
