find_package(GIF REQUIRED)
add_executable(test_render test_render.cpp test_render_outputs.cpp)
target_link_libraries(test_render PRIVATE ipbench_render GIF::GIF GTest::gtest_main ipbench_test_common)
add_dependencies(test_render ipbench)
target_compile_definitions(test_render PRIVATE
  IPBENCH_BIN="$<TARGET_FILE:ipbench>"
  IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  IPBENCH_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
gtest_discover_tests(test_render PROPERTIES TIMEOUT 600)
