# bench_mocap: BVH reading and writing speed (MB/s) on a large generated take: the whole
# clip parsed, the stream path (header, then one frame line at a time) and to_text.
add_executable(bench_mocap bench_mocap.cpp)
target_link_libraries(bench_mocap PRIVATE selfsim::core selfsim::systems benchmark::benchmark)
target_compile_options(bench_mocap PRIVATE -Wall -Wextra -Wpedantic)
set_target_properties(bench_mocap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
