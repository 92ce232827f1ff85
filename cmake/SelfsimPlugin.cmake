# selfsim_add_plugin(NAME SOURCES file... [LINK target...] [OUTPUT_DIRECTORY dir] [NO_INSTALL])
#
# Builds a selfsim plugin: a shared object named selfsim_NAME.so that exports one
# entry point (see selfsim/plugin/plugin.hpp, SELFSIM_PLUGIN), with the project's
# warnings. LINK names the systems it stands on (selfsim::guard, selfsim::perception...)
# and any other library; never another plugin. Works in the selfsim tree and, after
# find_package(selfsim), in any other project.
#
# In the selfsim tree the plugin lands in the build's plugins/ folder, which the core
# searches by default, and is installed beside the core's own plugins; it is listed in the
# global property SELFSIM_IN_TREE_PLUGINS (its folder: the target property
# SELFSIM_SOURCE_DIR). OUTPUT_DIRECTORY puts it elsewhere (test and benchmark plugins);
# NO_INSTALL leaves it out of the install.
function(selfsim_add_plugin NAME)
  cmake_parse_arguments(ARG "NO_INSTALL" "OUTPUT_DIRECTORY" "SOURCES;LINK" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "selfsim_add_plugin(${NAME}): no SOURCES given")
  endif()
  set(target selfsim_plugin_${NAME})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE selfsim::core ${ARG_LINK})
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME "selfsim_${NAME}"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  selfsim_target_warnings(${target})
  # GCC gives vague-linkage objects of the standard library (std::piecewise_construct...)
  # STB_GNU_UNIQUE binding, and glibc never unloads a library that first defines one: a
  # plugin could then never be closed. Ordinary weak symbols keep plugins unloadable.
  target_compile_options(${target} PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fno-gnu-unique>)
  if(ARG_OUTPUT_DIRECTORY)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY})
  elseif(DEFINED SELFSIM_PLUGIN_OUTPUT_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SELFSIM_PLUGIN_OUTPUT_DIR})
    # An in-tree plugin of the default search path: tests/apps/selfsim checks that its
    # README has the parameter table of every type it registers.
    set_property(GLOBAL APPEND PROPERTY SELFSIM_IN_TREE_PLUGINS ${NAME})
    set_property(TARGET ${target} PROPERTY SELFSIM_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
  endif()
  if(DEFINED SELFSIM_PLUGIN_INSTALL_DIR AND NOT ARG_NO_INSTALL)
    # Installed plugins find the system libraries two folders up (lib/selfsim/plugins -> lib).
    set_target_properties(${target} PROPERTIES INSTALL_RPATH "$ORIGIN/../..")
    install(TARGETS ${target} LIBRARY DESTINATION ${SELFSIM_PLUGIN_INSTALL_DIR})
  endif()
endfunction()

# Adds every immediate sub-folder of ROOT that has a CMakeLists.txt (one plugin each).
function(selfsim_add_plugin_folders ROOT)
  file(GLOB children LIST_DIRECTORIES true RELATIVE ${ROOT} ${ROOT}/*)
  list(SORT children)
  foreach(child ${children})
    if(EXISTS ${ROOT}/${child}/CMakeLists.txt)
      add_subdirectory(${ROOT}/${child})
    endif()
  endforeach()
endfunction()
