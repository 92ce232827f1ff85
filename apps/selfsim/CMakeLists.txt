# The `selfsim` command line: run, validate, plugins, robot, guard, motor-server, bvh, camera,
# calibrate, map, recognize.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_executable(selfsim ${cli_sources})
target_link_libraries(selfsim PRIVATE selfsim::core selfsim::robot selfsim::guard selfsim::motor selfsim::mocap
                                      selfsim::perception selfsim::mapping selfsim::matching CLI11::CLI11 ${OpenCV_LIBS})
selfsim_target_warnings(selfsim)
target_precompile_headers(selfsim PRIVATE <CLI/CLI.hpp> <Eigen/Core> <nlohmann/json.hpp> <string> <vector>)
set_target_properties(selfsim PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS selfsim EXPORT selfsimTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
