# The Python tests: pytest over the module built into ${IPBENCH_PYTHON_DIR}, run by ctest so the README's test
# command covers them. Exit code 5 ("no tests collected") would be a silent pass: it fails here like any other.
if(NOT IPBENCH_BUILD_PYTHON)
  return()
endif()
set(python_env
  "PYTHONPATH=${IPBENCH_PYTHON_DIR}:${PROJECT_SOURCE_DIR}/examples/python"
  "IPBENCH_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "IPBENCH_CLI=$<TARGET_FILE:ipbench>"
  "MPLBACKEND=Agg")
foreach(file test_run test_python_controllers test_examples)
  add_test(NAME python.${file}
    COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/${file}.py
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.${file} PROPERTIES ENVIRONMENT "${python_env}")
endforeach()

# compute() through the Python adapter allocates nothing on the C++ side: an embedded interpreter steps whole runs
# of a Python controller while tests/common/alloc_counter counts operator new and malloc.
add_executable(test_python_alloc test_python_no_allocation.cpp ${PROJECT_SOURCE_DIR}/src/python/py_controller.cpp)
target_link_libraries(test_python_alloc PRIVATE ipbench_host pybind11::embed GTest::gtest_main ipbench_test_alloc_counter)
target_compile_definitions(test_python_alloc PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_python_alloc ipbench_python)
gtest_discover_tests(test_python_alloc PROPERTIES ENVIRONMENT "PYTHONPATH=${IPBENCH_PYTHON_DIR}")
