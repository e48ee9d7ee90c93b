find_package(benchmark REQUIRED)
add_executable(bench_step bench_step.cpp)
target_link_libraries(bench_step PRIVATE ipbench_host benchmark::benchmark)
target_compile_definitions(bench_step PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_table4 bench_table4.cpp)
target_link_libraries(bench_table4 PRIVATE ipbench_commands benchmark::benchmark)
target_compile_definitions(bench_table4 PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_baselines2 bench_baselines2.cpp)
target_link_libraries(bench_baselines2 PRIVATE ipbench_host benchmark::benchmark)
target_compile_definitions(bench_baselines2 PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Step cost of the pid, fuzzy and fsmc baselines.
add_executable(bench_baselines1 bench_baselines1.cpp)
target_link_libraries(bench_baselines1 PRIVATE ipbench_host benchmark::benchmark)
target_compile_definitions(bench_baselines1 PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE ipbench_render benchmark::benchmark)
target_compile_definitions(bench_render PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  IPBENCH_BENCH_TMP="${CMAKE_CURRENT_BINARY_DIR}")

add_executable(bench_kfmpc bench_kfmpc.cpp)
target_link_libraries(bench_kfmpc PRIVATE ipbench_host benchmark::benchmark)
target_compile_definitions(bench_kfmpc PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# What `ipbench tune` adds per episode (optimizer, candidate blocks, designs) against the episode itself.
add_executable(bench_tune bench_tune.cpp)
target_link_libraries(bench_tune PRIVATE ipbench_tuner Pagmo::pagmo benchmark::benchmark)
target_compile_definitions(bench_tune PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# A Python controller's compute() seen from the C++ loop, against C++ controllers doing the same work.
if(IPBENCH_BUILD_PYTHON)
  add_executable(bench_python bench_python.cpp ${PROJECT_SOURCE_DIR}/src/python/py_controller.cpp)
  target_link_libraries(bench_python PRIVATE ipbench_host pybind11::embed benchmark::benchmark)
  target_compile_definitions(bench_python PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(bench_python ipbench_python)
endif()

# A study's work item (a sweep item through the study engine, process isolation, 1 worker) against raw mj_step for
# the same simulated time.
add_executable(bench_study bench_study.cpp)
target_link_libraries(bench_study PRIVATE ipbench_sweep benchmark::benchmark)
target_compile_definitions(bench_study PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
