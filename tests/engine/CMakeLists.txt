add_executable(test_engine test_work_pool.cpp test_process_pool.cpp test_experiment.cpp test_run_memory.cpp)
target_link_libraries(test_engine PRIVATE ipbench_host GTest::gtest_main ipbench_test_common)
target_compile_definitions(test_engine PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  $<$<BOOL:${IPBENCH_SANITIZE}>:IPBENCH_SANITIZED>)
gtest_discover_tests(test_engine)
