# Tests mirror the source tree. Every folder tests/<root>/<name>/ holding *.cpp files
# becomes one GoogleTest program, test_<root>_<name>, labelled <root>:<name> (so
# `ctest -L plugin:vision` runs one plugin's tests). A folder with its own
# CMakeLists.txt builds itself instead (fixtures, out-of-tree builds).
find_package(GTest REQUIRED)
include(GoogleTest)

set(SELFSIM_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/test_plugins)

# Definitions every test sees: where things are in the source and build trees.
function(selfsim_test_definitions target)
  target_compile_definitions(${target} PRIVATE
    SELFSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SELFSIM_BINARY_DIR="${PROJECT_BINARY_DIR}"
    SELFSIM_PLUGIN_DIR="${SELFSIM_PLUGIN_OUTPUT_DIR}"
    SELFSIM_TEST_PLUGIN_DIR="${SELFSIM_TEST_PLUGIN_DIR}"
    SELFSIM_CLI="$<TARGET_FILE:selfsim>")
endfunction()

# A plugin built only for tests; it lands in test_plugins/, not the default search path.
function(selfsim_add_test_plugin NAME)
  selfsim_add_plugin(${NAME} ${ARGN} OUTPUT_DIRECTORY ${SELFSIM_TEST_PLUGIN_DIR} NO_INSTALL)
  target_link_libraries(selfsim_plugin_${NAME} PRIVATE selfsim::systems)
endfunction()

# One precompiled header that every test program reuses: GoogleTest, gmock, Eigen and JSON
# are in nearly every test file and were most of its compile time.
# Its host is a test program too (with no tests), so that it is compiled exactly as they are
# (an object library would be position-independent code, not a position-independent
# executable, and GCC would refuse the header).
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/test_pch_host.cpp "// Hosts the tests' precompiled header.\n")
add_executable(selfsim_test_pch ${CMAKE_CURRENT_BINARY_DIR}/test_pch_host.cpp)
target_link_libraries(selfsim_test_pch PRIVATE selfsim::core selfsim::systems GTest::gtest GTest::gmock
                                               GTest::gtest_main)
selfsim_test_definitions(selfsim_test_pch)
selfsim_target_warnings(selfsim_test_pch)
target_precompile_headers(selfsim_test_pch PRIVATE <gtest/gtest.h> <gmock/gmock.h> <Eigen/Core> <Eigen/Geometry>
                          <nlohmann/json.hpp> <filesystem> <map> <memory> <string> <vector>)

# One GoogleTest program with a ctest entry per test case, labelled LABEL.
function(selfsim_add_gtest target label)
  add_executable(${target} ${ARGN})
  target_link_libraries(${target} PRIVATE selfsim::core selfsim::systems GTest::gtest GTest::gmock GTest::gtest_main)
  selfsim_test_definitions(${target})
  selfsim_target_warnings(${target})
  target_precompile_headers(${target} REUSE_FROM selfsim_test_pch)
  add_dependencies(${target} selfsim)
  gtest_discover_tests(${target}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    PROPERTIES LABELS "${label}"
    DISCOVERY_TIMEOUT 60)
endfunction()

function(selfsim_add_test_folder root label_root dir)
  get_filename_component(name ${dir} NAME)
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
    return()
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(sources)
    selfsim_add_gtest(test_${root}_${name} "${label_root}:${name}" ${sources})
  endif()
endfunction()

foreach(pair "core;core" "systems;system" "apps;app" "plugins;plugin" "sensors;sensor" "actuators;actuator" "actions;actions" "integration;integration")
  list(GET pair 0 root)
  list(GET pair 1 label_root)
  file(GLOB children LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/${root}/*)
  list(SORT children)
  foreach(child ${children})
    if(IS_DIRECTORY ${child})
      selfsim_add_test_folder(${root} ${label_root} ${child})
    endif()
  endforeach()
endforeach()

