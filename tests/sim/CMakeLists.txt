add_executable(test_sim test_metrics.cpp test_disturbance.cpp test_scenario.cpp test_scenario_defaults.cpp test_closed_loop.cpp test_signal_chain.cpp test_metric_descriptors.cpp
                        test_foreign_scenarios.cpp)
target_link_libraries(test_sim PRIVATE ipbench_host GTest::gtest_main ipbench_test_common)
target_compile_definitions(test_sim PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_sim)

# Allocation counting replaces operator new and malloc & co.: its own binary, so nothing else is affected.
add_executable(test_sim_alloc test_no_allocation.cpp)
target_link_libraries(test_sim_alloc PRIVATE ipbench_host GTest::gtest_main ipbench_test_alloc_counter ipbench_test_common)
target_compile_definitions(test_sim_alloc PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_sim_alloc)
