# bench_world: one step of world.virtual (through its plugin, as the scheduler runs it)
# with Leo and the human in configs/worlds/buttons.yaml. Target: under 200 microseconds.
add_executable(bench_world world_bench.cpp)
target_link_libraries(bench_world PRIVATE selfsim::core selfsim::systems benchmark::benchmark)
target_compile_options(bench_world PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(bench_world PRIVATE
  SELFSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SELFSIM_PLUGIN_DIR="${SELFSIM_PLUGIN_OUTPUT_DIR}")
set_target_properties(bench_world PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_dependencies(bench_world selfsim_plugin_virtual_world)
