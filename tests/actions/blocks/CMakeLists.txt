selfsim_add_gtest(test_actions_blocks "actions:blocks" ${CMAKE_CURRENT_SOURCE_DIR}/test_blocks.cpp)
add_dependencies(test_actions_blocks selfsim_plugin_actions_blocks)
