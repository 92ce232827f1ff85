# bench_guard: the collision guard against FCL (the checker MoveIt uses by default:
# fcl::Convex with libccd's GJK in a DynamicAABBTreeCollisionManager) on the same hulls
# and the same allowed set. Workloads: random poses (first contact), collision-free poses
# (every pair), and a stream of consecutive commands at the tick rate.
#   bench_guard [benchmark flags] [--urdf FILE [--package-path NAME=DIR ...]] ...
find_package(fcl REQUIRED)
add_executable(bench_guard guard_bench.cpp)
target_link_libraries(bench_guard PRIVATE selfsim::core selfsim::systems benchmark::benchmark fcl)
target_compile_options(bench_guard PRIVATE -Wall -Wextra)
target_compile_definitions(bench_guard PRIVATE SELFSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_guard PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
