# bench_guard: the collision guard against FCL (the checker MoveIt uses by default:
# fcl::Convex with libccd's GJK in a DynamicAABBTreeCollisionManager) on the same hulls
# and the same allowed set. Workloads: random poses (first contact), collision-free poses
# (every pair), a stream of consecutive commands at the tick rate (the guard's motion check
# at its margin), and the same stream's poses checked afresh at margin 0 (like for like).
#   bench_guard [benchmark flags] [--no-leo] [--machine TEXT] [--summary-json OUT]
#               [--urdf FILE [--package-path NAME=DIR ...] [--srdf FILE ...] [--summary-json OUT]] ...
# --summary-json after --urdf writes that robot's figures, before any --urdf Leo's
# (bench/guard/results/ holds them; README there says how they were made).
find_package(fcl REQUIRED)
add_executable(bench_guard guard_bench.cpp)
target_link_libraries(bench_guard PRIVATE selfsim::core selfsim::systems benchmark::benchmark fcl)
target_compile_options(bench_guard PRIVATE -Wall -Wextra)
target_compile_definitions(bench_guard PRIVATE SELFSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_guard PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
