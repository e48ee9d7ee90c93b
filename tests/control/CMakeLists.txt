add_executable(test_control test_riccati.cpp test_linear_model.cpp test_lti.cpp test_hinf.cpp test_kfmpc_design.cpp
  test_control_math.cpp test_kalman_filter.cpp)
target_link_libraries(test_control PRIVATE ipbench_control GTest::gtest_main)
gtest_discover_tests(test_control)
