# libselfsim_core: the kernel, and nothing else: plugin ABI and loader, registry, params,
# component, bus, scheduler, config, runtime, events, context tree, control server, util.
# Its headers are the plugin ABI (selfsim/plugin/abi.hpp lists them); it includes no
# system (.ci/check-layout refuses a kernel file that does).
configure_file(include/selfsim/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/selfsim/version.hpp @ONLY)

file(GLOB_RECURSE core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)

add_library(selfsim_core SHARED ${core_sources})
add_library(selfsim::core ALIAS selfsim_core)
set_target_properties(selfsim_core PROPERTIES
  OUTPUT_NAME selfsim_core
  EXPORT_NAME core
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
target_include_directories(selfsim_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# yaml-cpp is public: selfsim/config/yaml_reader.hpp, the one way to read YAML, is made of it.
target_link_libraries(selfsim_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json spdlog::spdlog yaml-cpp Threads::Threads
  PRIVATE ${CMAKE_DL_LIBS})
selfsim_target_warnings(selfsim_core)
# The heavy third-party headers nearly every source includes, compiled once per build
# (a large share of the build's time otherwise).
target_precompile_headers(selfsim_core PRIVATE
  <Eigen/Core> <Eigen/Geometry> <nlohmann/json.hpp> <spdlog/spdlog.h> <yaml-cpp/yaml.h>
  <map> <memory> <string> <vector>)
target_compile_definitions(selfsim_core PRIVATE
  SELFSIM_BUILD_PLUGIN_DIR="${SELFSIM_PLUGIN_OUTPUT_DIR}"
  SELFSIM_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${SELFSIM_PLUGIN_INSTALL_DIR}"
  SELFSIM_COMPILER_ID="${CMAKE_CXX_COMPILER_ID}-${CMAKE_CXX_COMPILER_VERSION}")

install(TARGETS selfsim_core EXPORT selfsimTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/selfsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN "*.in" EXCLUDE)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/selfsim/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/selfsim)
