find_package(GTest REQUIRED)
include(GoogleTest)

# Replaces operator new and malloc & co. (ASan: hooks its allocator) to count allocations: only the allocation-test
# binaries link it.
add_library(ipbench_test_alloc_counter OBJECT common/alloc_counter.cpp)
target_include_directories(ipbench_test_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
# Helpers of the tests that drive the ipbench binary (run_binary.hpp).
add_library(ipbench_test_common INTERFACE)
target_include_directories(ipbench_test_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(ipbench_test_common INTERFACE nlohmann_json::nlohmann_json)

# Where the SDK is installed for the tests that build plugins against it (tests/cli, tests/plugins).
set(IPBENCH_TEST_PREFIX ${CMAKE_BINARY_DIR}/test-install)

foreach(area control plant api controllers sim engine outputs host study table4 cli plugins render tune sweep stress site python slurm)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

# Layers point one way (docs/architecture.md): src/sim knows no controller, the engine no command, and so on.
add_test(NAME layers_point_one_way COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
         -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)
