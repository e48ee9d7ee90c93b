add_executable(test_stress_ladder test_ladder.cpp)
target_link_libraries(test_stress_ladder PRIVATE ipbench_stress GTest::gtest_main ipbench_test_common)
target_compile_definitions(test_stress_ladder PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_stress_ladder)

add_executable(test_stress test_stress.cpp)
target_link_libraries(test_stress PRIVATE ipbench_commands GTest::gtest_main ipbench_test_common)
target_compile_definitions(test_stress PRIVATE IPBENCH_BIN="$<TARGET_FILE:ipbench>"
  IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" IPBENCH_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  TRUE_STATE_PLUGIN="$<TARGET_FILE:true_state_declared_plugin>"
  $<$<BOOL:${IPBENCH_SANITIZE}>:IPBENCH_SANITIZED>)
add_dependencies(test_stress ipbench true_state_declared_plugin)
gtest_discover_tests(test_stress PROPERTIES TIMEOUT 900)

add_executable(test_stress_delay_margin test_delay_margin.cpp)
target_link_libraries(test_stress_delay_margin PRIVATE GTest::gtest_main ipbench_test_common Eigen3::Eigen)
target_compile_definitions(test_stress_delay_margin PRIVATE IPBENCH_BIN="$<TARGET_FILE:ipbench>"
  IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" IPBENCH_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
add_dependencies(test_stress_delay_margin ipbench)
gtest_discover_tests(test_stress_delay_margin PROPERTIES TIMEOUT 900)
