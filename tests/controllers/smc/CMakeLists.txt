add_executable(test_controller_smc test_smc.cpp)
target_link_libraries(test_controller_smc PRIVATE ipbench_sim GTest::gtest_main)
target_include_directories(test_controller_smc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(test_controller_smc PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_controller_smc)

add_executable(test_controller_smc_alloc ${CMAKE_CURRENT_SOURCE_DIR}/../common/no_allocation.cpp)
target_link_libraries(test_controller_smc_alloc PRIVATE ipbench_sim GTest::gtest_main ipbench_test_alloc_counter)
target_compile_definitions(test_controller_smc_alloc PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  IPBENCH_TEST_CONTROLLER="smc")
gtest_discover_tests(test_controller_smc_alloc)
