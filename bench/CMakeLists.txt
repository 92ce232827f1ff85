# Benchmarks (Google Benchmark). Each folder bench/<name>/ with *.cpp is one program,
# bench_<name>, in the build's bin/ folder. `bench/run [PRESET]` builds and runs them all.
find_package(benchmark REQUIRED)

file(GLOB children LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT children)
foreach(child ${children})
  if(NOT IS_DIRECTORY ${child})
    continue()
  endif()
  get_filename_component(name ${child} NAME)
  if(EXISTS ${child}/CMakeLists.txt)
    add_subdirectory(${child})
    continue()
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${child}/*.cpp)
  if(NOT sources)
    continue()
  endif()
  add_executable(bench_${name} ${sources})
  target_link_libraries(bench_${name} PRIVATE selfsim::core selfsim::systems benchmark::benchmark)
  target_compile_definitions(bench_${name} PRIVATE
    SELFSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SELFSIM_PLUGIN_DIR="${SELFSIM_PLUGIN_OUTPUT_DIR}"
    SELFSIM_BENCH_PLUGIN_DIR="${CMAKE_BINARY_DIR}/bench_plugins")
  set_target_properties(bench_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endforeach()
