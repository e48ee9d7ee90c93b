# End-to-end tests of the ipbench program, including an out-of-tree plugin built against the installed SDK
# (IPBENCH_TEST_PREFIX, set in tests/CMakeLists.txt).
set(IPBENCH_EXAMPLE_BUILD ${CMAKE_BINARY_DIR}/example-plugin-build)

add_test(NAME sdk_install COMMAND ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix ${IPBENCH_TEST_PREFIX})
set_tests_properties(sdk_install PROPERTIES FIXTURES_SETUP sdk)
string(REPLACE ";" "," IPBENCH_PUBLIC_HEADERS_CSV "${IPBENCH_PUBLIC_HEADERS}")
string(REPLACE ";" "," IPBENCH_PLUGIN_HEADERS_CSV "${IPBENCH_PLUGIN_HEADERS}")
add_test(NAME sdk_headers COMMAND ${CMAKE_COMMAND} -DINCLUDE_DIR=${IPBENCH_TEST_PREFIX}/include/ipbench
         -DPUBLIC=${IPBENCH_PUBLIC_HEADERS_CSV} -DPLUGIN=${IPBENCH_PLUGIN_HEADERS_CSV}
         -P ${PROJECT_SOURCE_DIR}/cmake/check_sdk_headers.cmake)
set_tests_properties(sdk_headers PROPERTIES FIXTURES_REQUIRED sdk)
add_test(NAME example_plugin_configure COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR}/examples/plugin_controller
         -B ${IPBENCH_EXAMPLE_BUILD} -DCMAKE_PREFIX_PATH=${IPBENCH_TEST_PREFIX} -DCMAKE_BUILD_TYPE=Release
         -DCMAKE_CXX_FLAGS=${CMAKE_CXX_FLAGS})
set_tests_properties(example_plugin_configure PROPERTIES FIXTURES_REQUIRED sdk FIXTURES_SETUP plugin_configured)
add_test(NAME example_plugin_build COMMAND ${CMAKE_COMMAND} --build ${IPBENCH_EXAMPLE_BUILD})
set_tests_properties(example_plugin_build PROPERTIES FIXTURES_REQUIRED plugin_configured FIXTURES_SETUP example_plugin)

# Deliberately broken plugins: no entry point, a newer ABI major, only the old C++ ABI 1 entry point, a table
# with a missing function.
add_library(broken_plugin_no_entry MODULE broken_no_entry.cpp)
add_library(broken_plugin_wrong_abi MODULE broken_wrong_abi.cpp)
add_library(broken_plugin_old_abi MODULE broken_old_abi.cpp)
add_library(broken_plugin_malformed MODULE broken_malformed.cpp)
foreach(t broken_plugin_wrong_abi broken_plugin_malformed)
  target_link_libraries(${t} PRIVATE ipbench_plugin_sdk)
endforeach()

add_executable(test_cli test_cli.cpp test_cli_outputs.cpp)
target_link_libraries(test_cli PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json ipbench_test_common)
add_dependencies(test_cli ipbench broken_plugin_no_entry broken_plugin_wrong_abi broken_plugin_old_abi
  broken_plugin_malformed)
target_compile_definitions(test_cli PRIVATE
  IPBENCH_BIN="$<TARGET_FILE:ipbench>"
  IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  IPBENCH_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  EXAMPLE_PLUGIN="${IPBENCH_EXAMPLE_BUILD}/libpole_placement_plugin.so"
  BROKEN_NO_ENTRY="$<TARGET_FILE:broken_plugin_no_entry>"
  BROKEN_WRONG_ABI="$<TARGET_FILE:broken_plugin_wrong_abi>"
  BROKEN_OLD_ABI="$<TARGET_FILE:broken_plugin_old_abi>"
  BROKEN_MALFORMED="$<TARGET_FILE:broken_plugin_malformed>")
gtest_discover_tests(test_cli PROPERTIES FIXTURES_REQUIRED example_plugin)

# Process isolation: a plugin that misbehaves on purpose, run beside lqr by `run` and `table4`.
add_library(isolation_fault_plugin MODULE faulty_plugin.cpp)
target_link_libraries(isolation_fault_plugin PRIVATE ipbench_plugin_sdk)
add_executable(test_isolation test_isolation.cpp)
target_link_libraries(test_isolation PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json ipbench_test_common)
add_dependencies(test_isolation ipbench isolation_fault_plugin)
target_compile_definitions(test_isolation PRIVATE
  IPBENCH_BIN="$<TARGET_FILE:ipbench>"
  IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  IPBENCH_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  FAULTY_PLUGIN="$<TARGET_FILE:isolation_fault_plugin>"
  $<$<BOOL:${IPBENCH_SANITIZE}>:IPBENCH_SANITIZED>)
gtest_discover_tests(test_isolation PROPERTIES TIMEOUT 300)

# `ipbench tune` end to end (small budgets), including the faulty plugin beside lqr.
add_executable(test_tune_cli test_tune.cpp)
target_link_libraries(test_tune_cli PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json ipbench_test_common)
add_dependencies(test_tune_cli ipbench isolation_fault_plugin)
target_compile_definitions(test_tune_cli PRIVATE
  IPBENCH_BIN="$<TARGET_FILE:ipbench>"
  IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  IPBENCH_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  FAULTY_PLUGIN="$<TARGET_FILE:isolation_fault_plugin>"
  $<$<BOOL:${IPBENCH_SANITIZE}>:IPBENCH_SANITIZED>)
gtest_discover_tests(test_tune_cli PROPERTIES TIMEOUT 600)
