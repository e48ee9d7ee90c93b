cmake_minimum_required(VERSION 3.25)
project(ipbench VERSION 0.1.0 LANGUAGES C CXX Fortran)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(IPBENCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(IPBENCH_BUILD_TESTS "Build the unit tests" ON)
option(IPBENCH_BUILD_BENCH "Build the Google Benchmark programs" ON)
if(IPBENCH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Eigen stops trusting glibc's malloc alignment under ASan (__SANITIZE_ADDRESS__) and switches to its own aligned
  # allocator, while the prebuilt libpagmo (Eigen members in its classes) uses plain malloc: a pagmo object freed
  # by our code would then be freed the wrong way. glibc's malloc is 16-byte aligned on x86-64, as Eigen needs.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-Wall> $<$<COMPILE_LANGUAGE:CXX>:-Wextra>)

include(GNUInstallDirs)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(mujoco REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(LAPACK REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of plugin libraries (host/plugins.cpp)
find_library(SLICOT_LIBRARY NAMES slicot REQUIRED)
# fuzzylite 6 (Debian libfuzzylite-dev): fuzzy inference of the fuzzy and fsmc controllers.
find_path(FUZZYLITE_INCLUDE_DIR fl/Headers.h REQUIRED)
find_library(FUZZYLITE_LIBRARY NAMES fuzzylite REQUIRED)

# Embeds a text file (default YAML, model XML) as a C++ string so the binary is self-contained.
function(ipbench_embed_text target var file)
  set(out ${CMAKE_CURRENT_BINARY_DIR}/embedded/${var}.hpp)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DIN=${file} -DOUT=${out} -DVAR=${var} -P ${PROJECT_SOURCE_DIR}/cmake/embed.cmake
    DEPENDS ${file} ${PROJECT_SOURCE_DIR}/cmake/embed.cmake)
  target_sources(${target} PRIVATE ${out})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/embedded)
endfunction()

# Layer 1: linear algebra and control design (Eigen + SLICOT only).
add_library(ipbench_control SHARED
  src/control/linear_model.cpp
  src/control/riccati.cpp
  src/control/lti.cpp
  src/control/frequency.cpp
  src/control/hinf.cpp
  src/control/laguerre.cpp
  src/control/kfmpc.cpp
  src/control/kalman_filter.cpp)
target_include_directories(ipbench_control PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ipbench>)
target_link_libraries(ipbench_control PUBLIC Eigen3::Eigen PRIVATE ${SLICOT_LIBRARY} LAPACK::LAPACK gfortran)
set_target_properties(ipbench_control PROPERTIES EXPORT_NAME control)

# Layer 1b: the controller API that in-tree controllers and plugins share (config blocks, interface, ABI).
add_library(ipbench_api SHARED
  src/api/config.cpp
  src/api/controller.cpp)
target_link_libraries(ipbench_api PUBLIC ipbench_control yaml-cpp)
set_target_properties(ipbench_api PROPERTIES EXPORT_NAME api)
target_compile_definitions(ipbench_api PUBLIC IPBENCH_VERSION_STRING="${PROJECT_VERSION}")

# The plugin SDK: header-only. api/ipbench_plugin.h is the plain-C ABI (only PODs cross it, so plugins need not
# match ipbench's compiler, standard library or sanitizer flags) and api/plugin.hpp its C++ wrapper over Eigen.
add_library(ipbench_plugin_sdk INTERFACE)
target_include_directories(ipbench_plugin_sdk INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/ipbench>)
target_link_libraries(ipbench_plugin_sdk INTERFACE Eigen3::Eigen)
set_target_properties(ipbench_plugin_sdk PROPERTIES EXPORT_NAME plugin_sdk)
add_library(ipbench::plugin_sdk ALIAS ipbench_plugin_sdk)

# Built-in controllers: one folder each under controllers/.
add_library(ipbench_controllers STATIC
  controllers/lqr/lqr.cpp
  controllers/common/kalman_estimator.cpp
  controllers/hinf/hinf.cpp
  controllers/smc/smc.cpp
  controllers/blqg/blqg.cpp
  controllers/pid/pid_law.cpp
  controllers/pid/pid.cpp
  controllers/fuzzy/fuzzy_engine.cpp
  controllers/fuzzy/fuzzy.cpp
  controllers/fsmc/fsmc_law.cpp
  controllers/fsmc/fsmc.cpp
  controllers/kfmpc/kfmpc.cpp
  controllers/registry.cpp)
target_include_directories(ipbench_controllers PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(ipbench_controllers SYSTEM PRIVATE ${FUZZYLITE_INCLUDE_DIR})
target_link_libraries(ipbench_controllers PUBLIC ipbench_api PRIVATE ${FUZZYLITE_LIBRARY})
ipbench_embed_text(ipbench_controllers lqr_default_yaml ${PROJECT_SOURCE_DIR}/controllers/lqr/default.yaml)
ipbench_embed_text(ipbench_controllers hinf_default_yaml ${PROJECT_SOURCE_DIR}/controllers/hinf/default.yaml)
ipbench_embed_text(ipbench_controllers smc_default_yaml ${PROJECT_SOURCE_DIR}/controllers/smc/default.yaml)
ipbench_embed_text(ipbench_controllers blqg_default_yaml ${PROJECT_SOURCE_DIR}/controllers/blqg/default.yaml)
ipbench_embed_text(ipbench_controllers pid_default_yaml ${PROJECT_SOURCE_DIR}/controllers/pid/default.yaml)
ipbench_embed_text(ipbench_controllers fuzzy_default_yaml ${PROJECT_SOURCE_DIR}/controllers/fuzzy/default.yaml)
ipbench_embed_text(ipbench_controllers fuzzy_rules_fll ${PROJECT_SOURCE_DIR}/controllers/fuzzy/rules.fll)
ipbench_embed_text(ipbench_controllers fsmc_default_yaml ${PROJECT_SOURCE_DIR}/controllers/fsmc/default.yaml)
ipbench_embed_text(ipbench_controllers fsmc_gain_rules_fll ${PROJECT_SOURCE_DIR}/controllers/fsmc/gain_rules.fll)
ipbench_embed_text(ipbench_controllers kfmpc_default_yaml ${PROJECT_SOURCE_DIR}/controllers/kfmpc/default.yaml)

# Layer 2: the MuJoCo plant.
add_library(ipbench_plant STATIC
  src/plant/cartpole_plant.cpp)
target_link_libraries(ipbench_plant PUBLIC ipbench_control mujoco::mujoco)
target_compile_definitions(ipbench_plant PUBLIC IPBENCH_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
ipbench_embed_text(ipbench_plant cartpole_xml ${PROJECT_SOURCE_DIR}/models/cartpole.xml)

# Layer 3: scenarios, disturbances, closed-loop runner, metrics. Knows controllers only through the interface.
add_library(ipbench_sim STATIC
  src/sim/scenario.cpp
  src/sim/disturbance.cpp
  src/sim/simulation.cpp
  src/sim/run_watch.cpp
  src/sim/metrics.cpp
  src/sim/metric_descriptors.cpp)
target_link_libraries(ipbench_sim PUBLIC ipbench_plant ipbench_api fmt::fmt)
ipbench_embed_text(ipbench_sim scenario_defaults_yaml ${PROJECT_SOURCE_DIR}/src/sim/scenario_defaults.yaml)

# Layer 4: the engine: prepared experiments (scenario, plant, context, configured controllers) and the worker pool.
add_library(ipbench_engine STATIC
  src/engine/experiment.cpp
  src/engine/work_pool.cpp
  src/engine/process_pool.cpp
  src/engine/plant_samples.cpp
  src/engine/controller_runs.cpp)
target_link_libraries(ipbench_engine PUBLIC ipbench_sim Threads::Threads PRIVATE fmt::fmt)

# Layer 5: outputs: files written atomically, output folders replaced as a unit, metrics/trace/design JSON,
# provenance.
add_library(ipbench_outputs STATIC
  src/outputs/writers.cpp
  src/outputs/output_folder.cpp)
target_link_libraries(ipbench_outputs PUBLIC ipbench_engine nlohmann_json::nlohmann_json spdlog::spdlog fmt::fmt)
target_compile_definitions(ipbench_outputs PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Layer 5b: the host: which controllers exist (built-ins, session registrations, plugins over the C ABI), where
# the program's own files are, and the one way a command prepares a scenario file.
add_library(ipbench_host STATIC
  src/host/catalog.cpp
  src/host/plugins.cpp
  src/host/data_files.cpp)
target_link_libraries(ipbench_host PUBLIC ipbench_outputs ipbench_controllers ${CMAKE_DL_LIBS} PRIVATE OpenSSL::Crypto)
target_compile_definitions(ipbench_host PRIVATE IPBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Layer 6: the study engine every many-run command uses: items, shards, the resume journal, one result record,
# shard files that carry their kind and spec, one merge.
add_library(ipbench_study STATIC
  src/study/journal.cpp
  src/study/shards.cpp
  src/study/record.cpp
  src/study/study.cpp)
target_link_libraries(ipbench_study PUBLIC ipbench_host)

# Layer 6b: statistics and plotting, shared by the studies' writers.
find_library(MGL_LIBRARY NAMES mgl REQUIRED)
# OpenCV encodes the figures' PNGs from MathGL's pixels (MathGL's own PNG writer aborts on a full disk).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgcodecs imgproc videoio)
add_library(ipbench_stats STATIC src/stats/stats.cpp)
add_library(ipbench_plot STATIC src/plot/plot.cpp)
target_include_directories(ipbench_stats PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_include_directories(ipbench_plot PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(ipbench_plot PUBLIC ${MGL_LIBRARY} PRIVATE opencv_core opencv_imgcodecs)

# Layer 7: the studies. Table 4 (spec, plan, rows, writers, the paper's figures).
add_library(ipbench_table4 STATIC
  src/table4/spec.cpp
  src/table4/plan.cpp
  src/table4/rows.cpp
  src/table4/writers.cpp
  src/table4/figures.cpp)
target_link_libraries(ipbench_table4 PUBLIC ipbench_study ipbench_stats ipbench_plot Threads::Threads)

# Videos (MuJoCo off-screen rendering through OSMesa; OpenCV draws overlays and encodes; giflib previews).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(GIF REQUIRED)
add_library(ipbench_render STATIC
  src/render/options.cpp
  src/render/tile_renderer.cpp
  src/render/frames.cpp
  src/render/video_file.cpp
  src/render/render.cpp)
target_link_libraries(ipbench_render PUBLIC ipbench_host opencv_core opencv_imgproc opencv_videoio
  PRIVATE PkgConfig::OSMESA GIF::GIF Threads::Threads)
ipbench_embed_text(ipbench_render render_default_yaml ${PROJECT_SOURCE_DIR}/src/render/default.yaml)

# Tuning (`ipbench tune`): every controller by pagmo's CMA-ES / NSGA-II on one cost and budget.
find_package(Pagmo REQUIRED)
add_library(ipbench_tuner STATIC
  src/tune/tunables.cpp
  src/tune/tune_report.cpp
  src/tune/tune.cpp)
target_link_libraries(ipbench_tuner PUBLIC ipbench_study ipbench_plot ipbench_stats PRIVATE Pagmo::pagmo)
ipbench_embed_text(ipbench_tuner tune_default_yaml ${PROJECT_SOURCE_DIR}/src/tune/default.yaml)

# Sweeps: any scenario keys over grids, ranges and samples, one work item per run.
add_library(ipbench_sweep STATIC src/sweep/sweep.cpp)
target_link_libraries(ipbench_sweep PUBLIC ipbench_study ipbench_plot ipbench_stats)
ipbench_embed_text(ipbench_sweep sweep_default_yaml ${PROJECT_SOURCE_DIR}/src/sweep/default.yaml)

# Stress ladders: where each controller breaks, effect by effect, with intervals and a score.
add_library(ipbench_stress STATIC src/stress/spec.cpp src/stress/ladder.cpp src/stress/stress.cpp src/stress/outputs.cpp)
target_link_libraries(ipbench_stress PUBLIC ipbench_study ipbench_plot ipbench_stats)
ipbench_embed_text(ipbench_stress stress_default_yaml ${PROJECT_SOURCE_DIR}/src/stress/default.yaml)

# The report site: static HTML over the outputs the other commands wrote.
add_library(ipbench_site STATIC src/site/site.cpp)
target_link_libraries(ipbench_site PUBLIC ipbench_host)
ipbench_embed_text(ipbench_site report_css ${PROJECT_SOURCE_DIR}/src/site/report.css)
ipbench_embed_text(ipbench_site report_js ${PROJECT_SOURCE_DIR}/src/site/report.js)

# Layer 8: the commands (run, list, linearize, design, table4, merge, slurm): what the CLI and Python call.
add_library(ipbench_commands STATIC
  src/commands/commands.cpp
  src/commands/table4.cpp
  src/commands/slurm.cpp
  src/commands/tuned_inputs.cpp
  src/commands/sweep.cpp
  src/commands/stress.cpp
  src/commands/tune.cpp
  src/commands/render.cpp
  src/commands/report.cpp
  src/commands/merge.cpp)
target_link_libraries(ipbench_commands PUBLIC ipbench_table4 ipbench_render ipbench_tuner ipbench_sweep ipbench_stress ipbench_site)

# Layer 9: the ipbench program (the command line over the commands).
add_executable(ipbench src/cli/main.cpp)
target_link_libraries(ipbench PRIVATE ipbench_commands CLI11::CLI11)
set_target_properties(ipbench PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# Layer 6b: the Python module (pybind11, Debian python3-pybind11 / pybind11-dev) over the same layers as the
# program: build/python/ipbench is the package (PYTHONPATH=build/python; docs/python.md). Debian's interpreter,
# /usr/bin/python3, is the one its NumPy, pytest and friends are installed for.
option(IPBENCH_BUILD_PYTHON "Build the Python module ipbench (needs pybind11-dev, python3-dev, python3-numpy)" ON)
if(IPBENCH_BUILD_PYTHON)
  if(NOT DEFINED PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the ipbench module is built for")
  endif()
  find_package(pybind11 2.10 CONFIG REQUIRED)
  set(IPBENCH_PYTHON_DIR ${CMAKE_BINARY_DIR}/python)
  # NO_EXTRAS: no link-time optimization (minutes of serial LTRANS for the whole engine, nothing gained: the
  # engine is the same code as the program's) and no stripping.
  pybind11_add_module(ipbench_python MODULE NO_EXTRAS src/python/module.cpp src/python/py_controller.cpp)
  target_link_libraries(ipbench_python PRIVATE ipbench_commands)
  set_target_properties(ipbench_python PROPERTIES OUTPUT_NAME _ipbench
    LIBRARY_OUTPUT_DIRECTORY ${IPBENCH_PYTHON_DIR}/ipbench
    BUILD_RPATH "${CMAKE_BINARY_DIR}/lib")
  # The pure-Python half of the package, copied beside the module at every build.
  file(GLOB IPBENCH_PY_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/python/ipbench/*.py)
  set(IPBENCH_PY_COPIES "")
  foreach(f ${IPBENCH_PY_SOURCES})
    get_filename_component(n ${f} NAME)
    add_custom_command(OUTPUT ${IPBENCH_PYTHON_DIR}/ipbench/${n}
      COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${IPBENCH_PYTHON_DIR}/ipbench/${n} DEPENDS ${f})
    list(APPEND IPBENCH_PY_COPIES ${IPBENCH_PYTHON_DIR}/ipbench/${n})
  endforeach()
  add_custom_target(ipbench_python_files ALL DEPENDS ${IPBENCH_PY_COPIES})
  add_dependencies(ipbench_python ipbench_python_files)
endif()

# Install and export the SDK so out-of-tree controllers can find_package(ipbench).
include(CMakePackageConfigHelpers)
install(TARGETS ipbench_control ipbench_api EXPORT ipbenchTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS ipbench_plugin_sdk EXPORT ipbenchPluginSdkTargets)
install(TARGETS ipbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The program's own files (the default Table 4 spec and its scenarios, the paper's values): an installed ipbench
# finds them in <prefix>/share/ipbench from any working folder (src/host/data_files.hpp).
install(DIRECTORY scenarios data DESTINATION ${CMAKE_INSTALL_DATADIR}/ipbench)
# The foreign models the shipped scenarios name (../models/third_party/... from scenarios/).
install(DIRECTORY models/third_party DESTINATION ${CMAKE_INSTALL_DATADIR}/ipbench/models)
# The public SDK. For plugins: the C ABI and its header-only C++ wrapper (IPBENCH_PLUGIN_HEADERS, target
# ipbench::plugin_sdk). Kept for C++ code that links ipbench's libraries (ipbench::api, ipbench::control): the
# in-tree controller interface, config blocks and the design tools (linear models, LTI helpers, Riccati/LQR/Kalman),
# which are bound to this ipbench build. Everything else in src/ is internal and is not installed; tests/cli's
# sdk_headers test checks that the installed tree is exactly this list, self-contained, and that the plugin headers
# include nothing but each other, Eigen and the standard library.
set(IPBENCH_PLUGIN_HEADERS
  api/ipbench_plugin.h
  api/controller_types.hpp
  api/plugin.hpp)
set(IPBENCH_PUBLIC_HEADERS
  ${IPBENCH_PLUGIN_HEADERS}
  api/config.hpp
  api/controller.hpp
  control/linear_model.hpp
  control/lti.hpp
  control/riccati.hpp)
foreach(h ${IPBENCH_PUBLIC_HEADERS})
  get_filename_component(dir ${h} DIRECTORY)
  install(FILES src/${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ipbench/${dir})
endforeach()
install(EXPORT ipbenchTargets NAMESPACE ipbench:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ipbench)
install(EXPORT ipbenchPluginSdkTargets NAMESPACE ipbench:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ipbench)
configure_package_config_file(cmake/ipbenchConfig.cmake.in ${CMAKE_BINARY_DIR}/ipbenchConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ipbench)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/ipbenchConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/ipbenchConfig.cmake ${CMAKE_BINARY_DIR}/ipbenchConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ipbench)

if(IPBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(IPBENCH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
add_subdirectory(tools)
