# Installs selfsim into a scratch prefix, builds hello_plugin/ against the installed
# package with find_package(selfsim) and selfsim_add_plugin(), and loads the result.
add_test(NAME core.out_of_tree_plugin
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/hello_plugin
          ${CMAKE_CURRENT_BINARY_DIR}/scratch)
set_tests_properties(core.out_of_tree_plugin PROPERTIES LABELS "core:out_of_tree" TIMEOUT 600)
