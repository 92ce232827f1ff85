# test_apps_selfsim: the `selfsim` command line as a user runs it, and the plugin READMEs'
# parameter tables (plugin_docs_test.cpp) against `selfsim plugins --describe TYPE
# --markdown`. It runs the built CLI over every in-tree plugin, so it depends on them all:
# selfsim_add_plugin lists each in SELFSIM_IN_TREE_PLUGINS.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
selfsim_add_gtest(test_apps_selfsim "app:selfsim" ${sources})

get_property(plugins GLOBAL PROPERTY SELFSIM_IN_TREE_PLUGINS)
set(plugin_dirs "")
foreach(plugin IN LISTS plugins)
  add_dependencies(test_apps_selfsim selfsim_plugin_${plugin})
  get_target_property(dir selfsim_plugin_${plugin} SELFSIM_SOURCE_DIR)
  file(RELATIVE_PATH dir ${PROJECT_SOURCE_DIR} ${dir})
  list(APPEND plugin_dirs "${plugin}=${dir}")
endforeach()
# "NAME=DIR,NAME=DIR,...", DIR relative to the source tree: "example=plugins/example".
list(JOIN plugin_dirs "," plugin_dirs)
target_compile_definitions(test_apps_selfsim PRIVATE SELFSIM_IN_TREE_PLUGINS="${plugin_dirs}")
