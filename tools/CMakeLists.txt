# Programs that produce the project's result files (not installed).
add_executable(kfmpc_sweep kfmpc_sweep.cpp)
target_link_libraries(kfmpc_sweep PRIVATE ipbench_host)
target_compile_definitions(kfmpc_sweep PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
