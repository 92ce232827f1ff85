# bench_udp: the UDP motor path on loopback (see bench_udp.cpp). Its own CMakeLists.txt so
# the udp_motor plugin, which the driver benchmark loads, is built first.
add_executable(bench_udp bench_udp.cpp)
target_link_libraries(bench_udp PRIVATE selfsim::core selfsim::systems benchmark::benchmark)
target_compile_options(bench_udp PRIVATE -Wall -Wextra -Wpedantic)
target_compile_definitions(bench_udp PRIVATE SELFSIM_PLUGIN_DIR="${SELFSIM_PLUGIN_OUTPUT_DIR}")
set_target_properties(bench_udp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_dependencies(bench_udp selfsim_plugin_udp_motor)
