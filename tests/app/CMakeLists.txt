add_executable(test_app test_output_folder.cpp)
target_link_libraries(test_app PRIVATE ipbench_app GTest::gtest_main ipbench_test_common)
target_compile_definitions(test_app PRIVATE IPBENCH_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
gtest_discover_tests(test_app)
