add_executable(test_api test_config.cpp)
target_link_libraries(test_api PRIVATE ipbench_api GTest::gtest_main)
gtest_discover_tests(test_api)
