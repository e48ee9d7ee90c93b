find_package(benchmark REQUIRED)
add_executable(bench_step bench_step.cpp)
target_link_libraries(bench_step PRIVATE ipbench_sim benchmark::benchmark)
target_compile_definitions(bench_step PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(bench_kfmpc bench_kfmpc.cpp)
target_link_libraries(bench_kfmpc PRIVATE ipbench_sim benchmark::benchmark)
target_compile_definitions(bench_kfmpc PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
