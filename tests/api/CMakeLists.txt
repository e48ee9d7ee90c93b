add_executable(test_api test_config.cpp)
target_link_libraries(test_api PRIVATE ipbench_api GTest::gtest_main)
gtest_discover_tests(test_api)

# The controller interface with the runner, the catalog and the built-ins: capabilities, n-state contexts, time bases.
add_executable(test_api_interface test_interface.cpp)
target_link_libraries(test_api_interface PRIVATE ipbench_commands ipbench_test_common GTest::gtest_main)
target_compile_definitions(test_api_interface PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_api_interface)
