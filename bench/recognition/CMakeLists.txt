# bench_recognition: the recognition benchmark (a CSV table and a confusion-matrix picture
# drawn with OpenCV) over seeded runs of configs/recognition.yaml.
add_executable(bench_recognition recognition_bench.cpp)
target_link_libraries(bench_recognition PRIVATE selfsim::core selfsim::systems benchmark::benchmark ${OpenCV_LIBS})
target_compile_definitions(bench_recognition PRIVATE SELFSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_recognition PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
