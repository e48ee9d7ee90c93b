add_executable(test_controller_pid test_pid.cpp)
target_link_libraries(test_controller_pid PRIVATE ipbench_commands  GTest::gtest_main ipbench_test_common)
add_dependencies(test_controller_pid ipbench)
target_compile_definitions(test_controller_pid PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  IPBENCH_BIN="$<TARGET_FILE:ipbench>" IPBENCH_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
gtest_discover_tests(test_controller_pid)
