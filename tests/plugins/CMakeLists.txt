# The plain-C plugin ABI (src/api/ipbench_plugin.h, loaded by src/app/plugins.cpp) end to end: a plugin written in
# C, the C++ example built with other compilers and standard-library modes against the installed SDK, a plugin
# that misbehaves on request, and the allocation-free compute() path through the adapter.

# The C example (examples/plugin_c), compiled as strict C11 with pedantic warnings as errors: the ABI header is C.
add_library(c_pole_placement_plugin MODULE ${PROJECT_SOURCE_DIR}/examples/plugin_c/pole_placement.c)
set_source_files_properties(${PROJECT_SOURCE_DIR}/examples/plugin_c/pole_placement.c PROPERTIES LANGUAGE C)
set_target_properties(c_pole_placement_plugin PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
  OUTPUT_NAME pole_placement_c_plugin)
target_compile_options(c_pole_placement_plugin PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(c_pole_placement_plugin PRIVATE ipbench_plugin_sdk m)

# The C example claiming ABI 2.7 with a longer table: loads into this 2.0 host.
add_library(newer_minor_plugin MODULE newer_minor_plugin.c)
set_target_properties(newer_minor_plugin PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(newer_minor_plugin PRIVATE ipbench_plugin_sdk m)

# The C example as a plugin of ABI 2.0 (a table without the 2.1 fields): loads, runs 4-state plants only.
add_library(old_minor_plugin MODULE old_minor_plugin.c)
set_target_properties(old_minor_plugin PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(old_minor_plugin PRIVATE ipbench_plugin_sdk m)

# Full-state feedback from StepInput::true_state, declaring that it reads it, and the same code not declaring it.
add_library(true_state_declared_plugin MODULE true_state_plugin.cpp)
target_compile_definitions(true_state_declared_plugin PRIVATE IPBENCH_TEST_DECLARE=1)
target_link_libraries(true_state_declared_plugin PRIVATE ipbench_plugin_sdk)
add_library(true_state_undeclared_plugin MODULE true_state_plugin.cpp)
target_compile_definitions(true_state_undeclared_plugin PRIVATE IPBENCH_TEST_DECLARE=0)
target_link_libraries(true_state_undeclared_plugin PRIVATE ipbench_plugin_sdk)

# Fail while loading (hostile_plugin.c): the host's first load of each runs in a worker.
foreach(mode DATA_ENTRY ABORT_CTOR HANG_CTOR SEGV_ENTRY)
  string(TOLOWER ${mode} lower)
  add_library(hostile_${lower}_plugin MODULE hostile_plugin.c)
  set_target_properties(hostile_${lower}_plugin PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_definitions(hostile_${lower}_plugin PRIVATE HOSTILE_${mode}=1)
  target_link_libraries(hostile_${lower}_plugin PRIVATE ipbench_plugin_sdk m)
  list(APPEND hostile_plugins hostile_${lower}_plugin)
endforeach()

# Misbehaves on request (statuses, exceptions) and reports every part of a design report.
add_library(faulty_plugin MODULE faulty_plugin.cpp)
target_link_libraries(faulty_plugin PRIVATE ipbench_plugin_sdk)

# The C++ example built against the installed SDK (fixture `sdk`, tests/cli) with clang++ and with an unoptimized
# debug-mode libstdc++ (-D_GLIBCXX_DEBUG changes the layout of std::vector & co.: harmless, none crosses the ABI).
# The g++ Release build is tests/cli's example_plugin fixture.
set(IPBENCH_EXAMPLE_SRC ${PROJECT_SOURCE_DIR}/examples/plugin_controller)
set(IPBENCH_EXAMPLE_BUILD ${CMAKE_BINARY_DIR}/example-plugin-build)
set(IPBENCH_EXAMPLE_CLANG_BUILD ${CMAKE_BINARY_DIR}/example-plugin-clang)
set(IPBENCH_EXAMPLE_DEBUG_BUILD ${CMAKE_BINARY_DIR}/example-plugin-glibcxx-debug)
find_program(IPBENCH_CLANGXX NAMES clang++)
set(example_fixtures example_plugin example_plugin_debug)
if(IPBENCH_CLANGXX)
  add_test(NAME example_plugin_clang_configure COMMAND ${CMAKE_COMMAND} -S ${IPBENCH_EXAMPLE_SRC}
           -B ${IPBENCH_EXAMPLE_CLANG_BUILD} -DCMAKE_PREFIX_PATH=${IPBENCH_TEST_PREFIX} -DCMAKE_BUILD_TYPE=Release
           -DCMAKE_CXX_COMPILER=${IPBENCH_CLANGXX})
  set_tests_properties(example_plugin_clang_configure PROPERTIES FIXTURES_REQUIRED sdk
                       FIXTURES_SETUP example_plugin_clang_configured)
  add_test(NAME example_plugin_clang_build COMMAND ${CMAKE_COMMAND} --build ${IPBENCH_EXAMPLE_CLANG_BUILD})
  set_tests_properties(example_plugin_clang_build PROPERTIES FIXTURES_REQUIRED example_plugin_clang_configured
                       FIXTURES_SETUP example_plugin_clang)
  list(APPEND example_fixtures example_plugin_clang)
  set(clang_plugin ${IPBENCH_EXAMPLE_CLANG_BUILD}/libpole_placement_plugin.so)
else()
  set(clang_plugin "")  # the test skips the clang++ comparison
endif()
add_test(NAME example_plugin_debug_configure COMMAND ${CMAKE_COMMAND} -S ${IPBENCH_EXAMPLE_SRC}
         -B ${IPBENCH_EXAMPLE_DEBUG_BUILD} -DCMAKE_PREFIX_PATH=${IPBENCH_TEST_PREFIX} -DCMAKE_BUILD_TYPE=Debug
         "-DCMAKE_CXX_FLAGS_DEBUG=-O0 -g -D_GLIBCXX_DEBUG")
set_tests_properties(example_plugin_debug_configure PROPERTIES FIXTURES_REQUIRED sdk
                     FIXTURES_SETUP example_plugin_debug_configured)
add_test(NAME example_plugin_debug_build COMMAND ${CMAKE_COMMAND} --build ${IPBENCH_EXAMPLE_DEBUG_BUILD})
set_tests_properties(example_plugin_debug_build PROPERTIES FIXTURES_REQUIRED example_plugin_debug_configured
                     FIXTURES_SETUP example_plugin_debug)

# The C example built with its own CMake project against the installed SDK: find_package(ipbench) works in a
# C-only project and ipbench::plugin_sdk is all it needs.
set(IPBENCH_EXAMPLE_C_BUILD ${CMAKE_BINARY_DIR}/example-c-plugin-build)
add_test(NAME example_c_plugin_configure COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR}/examples/plugin_c
         -B ${IPBENCH_EXAMPLE_C_BUILD} -DCMAKE_PREFIX_PATH=${IPBENCH_TEST_PREFIX} -DCMAKE_BUILD_TYPE=Release)
set_tests_properties(example_c_plugin_configure PROPERTIES FIXTURES_REQUIRED sdk FIXTURES_SETUP example_c_plugin_configured)
add_test(NAME example_c_plugin_build COMMAND ${CMAKE_COMMAND} --build ${IPBENCH_EXAMPLE_C_BUILD})
set_tests_properties(example_c_plugin_build PROPERTIES FIXTURES_REQUIRED example_c_plugin_configured
                     FIXTURES_SETUP example_c_plugin)
list(APPEND example_fixtures example_c_plugin)

# One fixture for all builds of the examples (gtest_discover_tests cannot pass a list of fixtures).
add_test(NAME example_plugin_builds COMMAND ${CMAKE_COMMAND} -E true)
set_tests_properties(example_plugin_builds PROPERTIES FIXTURES_REQUIRED "${example_fixtures}"
                     FIXTURES_SETUP example_plugin_all_builds)

set(plugin_definitions
  IPBENCH_BIN="$<TARGET_FILE:ipbench>"
  IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  IPBENCH_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  EXAMPLE_PLUGIN="${IPBENCH_EXAMPLE_BUILD}/libpole_placement_plugin.so"
  EXAMPLE_PLUGIN_CLANG="${clang_plugin}"
  EXAMPLE_PLUGIN_DEBUG="${IPBENCH_EXAMPLE_DEBUG_BUILD}/libpole_placement_plugin.so"
  C_PLUGIN="$<TARGET_FILE:c_pole_placement_plugin>"
  C_PLUGIN_INSTALLED_SDK="${IPBENCH_EXAMPLE_C_BUILD}/libpole_placement_c_plugin.so"
  FAULTY_PLUGIN="$<TARGET_FILE:faulty_plugin>"
  NEWER_MINOR_PLUGIN="$<TARGET_FILE:newer_minor_plugin>"
  OLD_MINOR_PLUGIN="$<TARGET_FILE:old_minor_plugin>"
  TRUE_STATE_DECLARED_PLUGIN="$<TARGET_FILE:true_state_declared_plugin>"
  TRUE_STATE_UNDECLARED_PLUGIN="$<TARGET_FILE:true_state_undeclared_plugin>"
  HOSTILE_DATA_ENTRY_PLUGIN="$<TARGET_FILE:hostile_data_entry_plugin>"
  HOSTILE_ABORT_CTOR_PLUGIN="$<TARGET_FILE:hostile_abort_ctor_plugin>"
  HOSTILE_HANG_CTOR_PLUGIN="$<TARGET_FILE:hostile_hang_ctor_plugin>"
  HOSTILE_SEGV_ENTRY_PLUGIN="$<TARGET_FILE:hostile_segv_entry_plugin>")

add_executable(test_plugins test_plugins.cpp)
target_link_libraries(test_plugins PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json ipbench_test_common)
add_dependencies(test_plugins ipbench c_pole_placement_plugin faulty_plugin newer_minor_plugin old_minor_plugin
                 true_state_declared_plugin true_state_undeclared_plugin ${hostile_plugins})
target_compile_definitions(test_plugins PRIVATE ${plugin_definitions} $<$<BOOL:${IPBENCH_SANITIZE}>:IPBENCH_SANITIZED>)
gtest_discover_tests(test_plugins PROPERTIES FIXTURES_REQUIRED example_plugin_all_builds)

# compute() through the adapter allocates nothing (its own binary: it replaces operator new and malloc & co.).
add_executable(test_plugins_alloc test_plugin_no_allocation.cpp)
target_link_libraries(test_plugins_alloc PRIVATE ipbench_host GTest::gtest_main ipbench_test_alloc_counter)
add_dependencies(test_plugins_alloc c_pole_placement_plugin)
target_compile_definitions(test_plugins_alloc PRIVATE ${plugin_definitions})
gtest_discover_tests(test_plugins_alloc PROPERTIES FIXTURES_REQUIRED example_plugin)

# The plugin adapter in-process: a design model of any size crosses ABI 2.1 and is refused to an ABI 2.0 plugin.
add_executable(test_plugin_context test_plugin_context.cpp)
target_link_libraries(test_plugin_context PRIVATE ipbench_host GTest::gtest_main)
add_dependencies(test_plugin_context old_minor_plugin true_state_declared_plugin true_state_undeclared_plugin
                 c_pole_placement_plugin)
target_compile_definitions(test_plugin_context PRIVATE ${plugin_definitions})
gtest_discover_tests(test_plugin_context)
