# bench_virtual_human: one tick of the virtual human (scenario, arm IK, forward kinematics,
# suit readings, face points); links the plugin's static support library.
add_executable(bench_virtual_human bench_virtual_human.cpp)
target_link_libraries(bench_virtual_human PRIVATE selfsim::core selfsim::systems selfsim_virtual_human_support benchmark::benchmark)
target_compile_definitions(bench_virtual_human PRIVATE SELFSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_virtual_human PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
