add_executable(test_controller_hinf test_hinf.cpp)
target_link_libraries(test_controller_hinf PRIVATE ipbench_sim GTest::gtest_main)
target_include_directories(test_controller_hinf PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(test_controller_hinf PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_controller_hinf)

add_executable(test_controller_hinf_alloc ${CMAKE_CURRENT_SOURCE_DIR}/../common/no_allocation.cpp)
target_link_libraries(test_controller_hinf_alloc PRIVATE ipbench_sim GTest::gtest_main ipbench_test_alloc_counter)
target_compile_definitions(test_controller_hinf_alloc PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  IPBENCH_TEST_CONTROLLER="hinf")
gtest_discover_tests(test_controller_hinf_alloc)
