add_executable(test_report test_table4.cpp test_table4_paths.cpp test_figures.cpp test_frequency.cpp)
target_link_libraries(test_report PRIVATE ipbench_commands GTest::gtest_main ipbench_test_common opencv_core
  opencv_imgcodecs)
add_dependencies(test_report ipbench)
target_compile_definitions(test_report PRIVATE
  IPBENCH_BIN="$<TARGET_FILE:ipbench>"
  IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  IPBENCH_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  EXAMPLE_PLUGIN="${CMAKE_BINARY_DIR}/example-plugin-build/libpole_placement_plugin.so"
  IPBENCH_TEST_PREFIX="${CMAKE_BINARY_DIR}/test-install")
gtest_discover_tests(test_report PROPERTIES FIXTURES_REQUIRED example_plugin TIMEOUT 1500)
