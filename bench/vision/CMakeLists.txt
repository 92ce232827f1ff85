# bench_vision: the vision chain (and the overhead renderer) per 640x480 frame; links
# OpenCV and the vision helpers, so it builds itself.
add_executable(bench_vision bench_vision.cpp)
target_link_libraries(bench_vision PRIVATE selfsim::core selfsim::systems benchmark::benchmark)
target_compile_definitions(bench_vision PRIVATE SELFSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_vision PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
