add_executable(test_controller_blqg test_blqg.cpp)
target_link_libraries(test_controller_blqg PRIVATE ipbench_sim GTest::gtest_main)
target_include_directories(test_controller_blqg PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(test_controller_blqg PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_controller_blqg)

add_executable(test_controller_blqg_alloc ${CMAKE_CURRENT_SOURCE_DIR}/../common/no_allocation.cpp)
target_link_libraries(test_controller_blqg_alloc PRIVATE ipbench_sim GTest::gtest_main ipbench_test_alloc_counter)
target_compile_definitions(test_controller_blqg_alloc PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  IPBENCH_TEST_CONTROLLER="blqg")
gtest_discover_tests(test_controller_blqg_alloc)
