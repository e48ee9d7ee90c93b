add_executable(test_plant test_cartpole_plant.cpp)
target_link_libraries(test_plant PRIVATE ipbench_plant GTest::gtest_main)
gtest_discover_tests(test_plant)
