# libselfsim_core: the registry, plugin loader, config, scheduler, bus, event log,
# context tree and the systems of DESIGN.md section 3. One folder per system under
# include/selfsim/ and src/; sources are picked up per folder.
configure_file(include/selfsim/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/selfsim/version.hpp @ONLY)

file(GLOB_RECURSE core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(FILTER core_sources EXCLUDE REGEX "/src/cli/")

add_library(selfsim_core SHARED ${core_sources})
add_library(selfsim::core ALIAS selfsim_core)
set_target_properties(selfsim_core PROPERTIES
  OUTPUT_NAME selfsim_core
  EXPORT_NAME core
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(selfsim_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# urdfdom and assimp read robot models; Bullet (double precision only, DESIGN.md section
# 3) is the collision guard's; its imported target carries -DBT_USE_DOUBLE_PRECISION.
target_link_libraries(selfsim_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json spdlog::spdlog Threads::Threads
  PRIVATE yaml-cpp urdfdom::urdfdom_model assimp::assimp PkgConfig::BULLET ZLIB::ZLIB ${CMAKE_DL_LIBS})
target_compile_options(selfsim_core PRIVATE -Wall -Wextra -Wpedantic
  # GCC 12 warns falsely about "literal" + std::string (GCC bug 105651).
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-stringop-overflow -Wno-restrict>)
# The heavy third-party headers nearly every source includes, compiled once per build
# (a large share of the build's time otherwise).
target_precompile_headers(selfsim_core PRIVATE
  <Eigen/Core> <Eigen/Geometry> <nlohmann/json.hpp> <spdlog/spdlog.h> <yaml-cpp/yaml.h>
  <map> <memory> <string> <vector>)
target_compile_definitions(selfsim_core PRIVATE
  SELFSIM_BUILD_PLUGIN_DIR="${SELFSIM_PLUGIN_OUTPUT_DIR}"
  SELFSIM_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${SELFSIM_PLUGIN_INSTALL_DIR}"
  SELFSIM_COMPILER_ID="${CMAKE_CXX_COMPILER_ID}-${CMAKE_CXX_COMPILER_VERSION}")

file(GLOB_RECURSE cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp)
add_executable(selfsim ${cli_sources})
target_link_libraries(selfsim PRIVATE selfsim_core CLI11::CLI11 yaml-cpp)
target_link_libraries(selfsim PRIVATE ${OpenCV_LIBS})
target_compile_options(selfsim PRIVATE -Wall -Wextra -Wpedantic)
target_precompile_headers(selfsim PRIVATE <CLI/CLI.hpp> <Eigen/Core> <nlohmann/json.hpp> <string> <vector>)
set_target_properties(selfsim PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# The installed CMake package: find_package(selfsim) gives selfsim::core and selfsim_add_plugin().
include(CMakePackageConfigHelpers)
install(TARGETS selfsim_core selfsim EXPORT selfsimTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/selfsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN "*.in" EXCLUDE)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/selfsim/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/selfsim)
set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/selfsim)
install(EXPORT selfsimTargets NAMESPACE selfsim:: DESTINATION ${config_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/selfsimConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/selfsimConfig.cmake INSTALL_DESTINATION ${config_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/selfsimConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/selfsimConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/selfsimConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/SelfsimPlugin.cmake
  DESTINATION ${config_dir})
