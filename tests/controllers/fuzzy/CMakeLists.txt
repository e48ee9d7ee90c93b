add_executable(test_controller_fuzzy test_fuzzy.cpp)
find_package(Threads REQUIRED)
target_link_libraries(test_controller_fuzzy PRIVATE ipbench_commands GTest::gtest_main Threads::Threads ipbench_test_common)
target_include_directories(test_controller_fuzzy SYSTEM PRIVATE ${FUZZYLITE_INCLUDE_DIR})
add_dependencies(test_controller_fuzzy ipbench)
target_compile_definitions(test_controller_fuzzy PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  IPBENCH_BIN="$<TARGET_FILE:ipbench>" IPBENCH_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
gtest_discover_tests(test_controller_fuzzy)

# Allocation counting replaces the global operator new: its own binary (pid, fuzzy and fsmc).
add_executable(test_baselines1_no_allocation test_no_allocation.cpp)
target_link_libraries(test_baselines1_no_allocation PRIVATE ipbench_commands GTest::gtest_main ipbench_test_alloc_counter ipbench_test_common)
target_compile_definitions(test_baselines1_no_allocation PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_baselines1_no_allocation)
