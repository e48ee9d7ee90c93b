add_executable(test_controller_fsmc test_fsmc.cpp)
target_link_libraries(test_controller_fsmc PRIVATE ipbench_commands GTest::gtest_main ipbench_test_common)
target_compile_definitions(test_controller_fsmc PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  IPBENCH_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
gtest_discover_tests(test_controller_fsmc)
