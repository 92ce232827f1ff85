# bench_core: benchmarks of the core (Google Benchmark).
#   plugin_load_bench.cpp  plugin load + register time per plugin, for 1 and 20 plugins
#   scheduler_bench.cpp    scheduler overhead per component-tick, 1 / 50 / 200 no-op components
#
# The load benchmark needs 20 distinct plugins (distinct plugin and type names, since the
# registry refuses duplicates): bench_plugin.cpp is built 20 times as bench_1 .. bench_20
# into ${CMAKE_BINARY_DIR}/bench_plugins, outside the default plugin folder, so that
# `selfsim plugins` and the tests never see them. They are not installed.
set(bench_plugin_dir ${CMAKE_BINARY_DIR}/bench_plugins)
set(bench_plugin_count 20)

set(bench_plugin_targets)
foreach(i RANGE 1 ${bench_plugin_count})
  selfsim_add_plugin(bench_${i} SOURCES bench_plugin.cpp OUTPUT_DIRECTORY ${bench_plugin_dir} NO_INSTALL)
  set(target selfsim_plugin_bench_${i})
  target_compile_definitions(${target} PRIVATE BENCH_PLUGIN_NAME=bench_${i})
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  list(APPEND bench_plugin_targets ${target})
endforeach()

add_executable(bench_core plugin_load_bench.cpp scheduler_bench.cpp)
target_link_libraries(bench_core PRIVATE selfsim::core selfsim::systems benchmark::benchmark benchmark::benchmark_main ${CMAKE_DL_LIBS})
target_compile_options(bench_core PRIVATE -Wall -Wextra)
target_compile_definitions(bench_core PRIVATE SELFSIM_BENCH_PLUGIN_DIR="${bench_plugin_dir}")
set_target_properties(bench_core PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# Building bench_core builds the plugins it loads.
add_dependencies(bench_core ${bench_plugin_targets})
