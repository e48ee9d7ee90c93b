add_executable(test_tune test_tunables.cpp test_objective.cpp)
target_link_libraries(test_tune PRIVATE ipbench_tuner GTest::gtest_main ipbench_test_common)
target_compile_definitions(test_tune PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_tune)
