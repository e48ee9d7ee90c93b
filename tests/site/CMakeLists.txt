add_executable(test_site test_site.cpp)
target_link_libraries(test_site PRIVATE GTest::gtest ipbench_test_common ipbench_sim)
target_compile_definitions(test_site PRIVATE IPBENCH_BIN="$<TARGET_FILE:ipbench>"
  IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" IPBENCH_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
add_dependencies(test_site ipbench)
# The small results folder the tests read is made once, before them (test_site --make-results).
add_test(NAME site.results COMMAND test_site --make-results)
set_tests_properties(site.results PROPERTIES FIXTURES_SETUP site_results TIMEOUT 900)
gtest_discover_tests(test_site PROPERTIES FIXTURES_REQUIRED site_results TIMEOUT 900)

# The site in a real browser (headless Chromium through chromedriver and Selenium, scripts/setup.sh installs them),
# with the Python interpreter of the module: normal leg only, like every Python test.
if(IPBENCH_BUILD_PYTHON)
  set(site_env
    "PYTHONPATH=${IPBENCH_PYTHON_DIR}:${CMAKE_CURRENT_SOURCE_DIR}"
    "IPBENCH_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "IPBENCH_CLI=$<TARGET_FILE:ipbench>"
    "IPBENCH_SITE_RESULTS=${CMAKE_CURRENT_BINARY_DIR}/tmp/site_results"
    "IPBENCH_SITE_SHOTS=${CMAKE_CURRENT_BINARY_DIR}")
  # The checker itself: a page with each kind of fault must be caught.
  add_test(NAME site.checker
    COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_site_check.py
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  add_test(NAME site.browser
    COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_site_browser.py
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(site.checker PROPERTIES ENVIRONMENT "${site_env}" TIMEOUT 600)
  set_tests_properties(site.browser PROPERTIES ENVIRONMENT "${site_env}" TIMEOUT 900 FIXTURES_REQUIRED site_results)
endif()
