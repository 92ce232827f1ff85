selfsim_add_gtest(test_actions_blocks "actions:blocks" ${CMAKE_CURRENT_SOURCE_DIR}/blocks_test.cpp)
add_dependencies(test_actions_blocks selfsim_plugin_actions_blocks)
