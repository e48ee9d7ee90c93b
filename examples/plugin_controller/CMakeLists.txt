# An out-of-tree ipbench controller: built against an installed ipbench with find_package(ipbench).
cmake_minimum_required(VERSION 3.25)
project(ipbench_example_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(ipbench 0.1 REQUIRED)
add_library(pole_placement_plugin MODULE pole_placement.cpp)
target_link_libraries(pole_placement_plugin PRIVATE ipbench::api)
