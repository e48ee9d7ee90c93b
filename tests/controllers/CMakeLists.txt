# A controller's test binary (test_<name>.cpp in the calling folder).
function(ipbench_controller_test name)
  add_executable(test_controller_${name} test_${name}.cpp)
  target_link_libraries(test_controller_${name} PRIVATE ipbench_commands GTest::gtest_main ipbench_test_common)
  target_include_directories(test_controller_${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_compile_definitions(test_controller_${name} PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_controller_${name})
endfunction()

# Its allocation test (common/no_allocation.cpp): a binary of its own, as the counter replaces operator new.
function(ipbench_controller_alloc_test name)
  add_executable(test_controller_${name}_alloc ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/common/no_allocation.cpp)
  target_link_libraries(test_controller_${name}_alloc PRIVATE ipbench_commands GTest::gtest_main ipbench_test_alloc_counter ipbench_test_common)
  target_compile_definitions(test_controller_${name}_alloc PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    IPBENCH_TEST_CONTROLLER="${name}")
  gtest_discover_tests(test_controller_${name}_alloc)
endfunction()

# One folder per controller, mirroring controllers/.
file(GLOB controller_test_dirs LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${controller_test_dirs})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
