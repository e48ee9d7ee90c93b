add_executable(test_outputs test_output_folder.cpp)
target_link_libraries(test_outputs PRIVATE ipbench_host GTest::gtest_main ipbench_test_common)
target_compile_definitions(test_outputs PRIVATE IPBENCH_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
gtest_discover_tests(test_outputs)
