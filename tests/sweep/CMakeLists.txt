add_executable(test_sweep test_sweep.cpp)
target_link_libraries(test_sweep PRIVATE ipbench_commands GTest::gtest_main ipbench_test_common)
target_compile_definitions(test_sweep PRIVATE IPBENCH_BIN="$<TARGET_FILE:ipbench>"
  IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" IPBENCH_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  $<$<BOOL:${IPBENCH_SANITIZE}>:IPBENCH_SANITIZED>)
add_dependencies(test_sweep ipbench)
gtest_discover_tests(test_sweep)
