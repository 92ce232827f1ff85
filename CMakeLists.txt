cmake_minimum_required(VERSION 3.25)
project(selfsim VERSION 0.1.0 DESCRIPTION "Robots that infer goals using themselves as the simulator" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SELFSIM_BUILD_TESTS "Build the tests under tests/" ON)
option(SELFSIM_BUILD_BENCH "Build the benchmarks under bench/" ON)
option(SELFSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SelfsimDependencies)
include(SelfsimWarnings)
include(SelfsimSystem)
include(SelfsimPlugin)

if(SELFSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Every plugin lands in one folder of the build tree, which the core searches by default.
set(SELFSIM_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/lib/selfsim/plugins)
set(SELFSIM_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/selfsim/plugins)

# The layers, bottom up: the kernel, the thesis's systems, the command line, the plugins.
add_subdirectory(core)
add_subdirectory(systems)
add_subdirectory(apps/selfsim)
foreach(plugin_root plugins sensors actuators actions)
  selfsim_add_plugin_folders(${CMAKE_CURRENT_SOURCE_DIR}/${plugin_root})
endforeach()

if(SELFSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SELFSIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# The installed CMake package: find_package(selfsim) gives selfsim::core, the systems
# (selfsim::guard, selfsim::perception, ...) and selfsim_add_plugin().
include(CMakePackageConfigHelpers)
set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/selfsim)
install(EXPORT selfsimTargets NAMESPACE selfsim:: DESTINATION ${config_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/selfsimConfig.cmake.in
  ${PROJECT_BINARY_DIR}/selfsimConfig.cmake INSTALL_DESTINATION ${config_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/selfsimConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES
  ${PROJECT_BINARY_DIR}/selfsimConfig.cmake
  ${PROJECT_BINARY_DIR}/selfsimConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/SelfsimPlugin.cmake
  ${PROJECT_SOURCE_DIR}/cmake/SelfsimWarnings.cmake
  DESTINATION ${config_dir})
