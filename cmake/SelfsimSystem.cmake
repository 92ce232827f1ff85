# selfsim_add_system(NAME [DEPENDS selfsim::other...] [PUBLIC_LINK target...] [PRIVATE_LINK target...])
#
# One thesis system: the shared library libselfsim_NAME, exported as selfsim::NAME, from
# systems/NAME/src/**.cpp with the public headers of systems/NAME/include. It stands on the
# kernel (selfsim::core) and on the systems it DEPENDS on, never on a plugin. Every system
# is also listed in the interface target selfsim::systems (what the tests and benchmarks
# link).
add_library(selfsim_systems INTERFACE)
add_library(selfsim::systems ALIAS selfsim_systems)

function(selfsim_add_system NAME)
  cmake_parse_arguments(ARG "" "" "DEPENDS;PUBLIC_LINK;PRIVATE_LINK" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  if(NOT sources)
    message(FATAL_ERROR "selfsim_add_system(${NAME}): no sources under ${CMAKE_CURRENT_SOURCE_DIR}/src")
  endif()
  set(target selfsim_${NAME})
  add_library(${target} SHARED ${sources})
  add_library(selfsim::${NAME} ALIAS ${target})
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME selfsim_${NAME}
    EXPORT_NAME ${NAME}
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib
    INSTALL_RPATH "$ORIGIN")
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC selfsim::core ${ARG_DEPENDS} ${ARG_PUBLIC_LINK} PRIVATE ${ARG_PRIVATE_LINK})
  selfsim_target_warnings(${target})
  target_precompile_headers(${target} PRIVATE <Eigen/Core> <Eigen/Geometry> <nlohmann/json.hpp> <map> <memory> <string>
                            <vector>)
  target_link_libraries(selfsim_systems INTERFACE selfsim::${NAME})
  install(TARGETS ${target} EXPORT selfsimTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/selfsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
